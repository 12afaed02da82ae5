#include "compiler/geojson_ids.h"

#include <gtest/gtest.h>

#include <chrono>

#include "compiler/edits/flatten.h"
#include "compiler/validate.h"
#include "tests/test_util.h"

namespace r3dm {
namespace {

TEST(GeoJsonIds, TheIdMemberElseThePropertiesId) {
  const auto ids = geojson_feature_ids(
      R"({"type": "FeatureCollection", "features": [
          {"type": "Feature", "id": 7, "properties": {"id": "x"}, "geometry": null},
          {"type": "Feature", "id": "b", "geometry": null},
          {"type": "Feature", "properties": {"id": 3}, "geometry": null},
          {"type": "Feature", "properties": {}, "geometry": null}]})");
  ASSERT_TRUE(ids.has_value());
  ASSERT_EQ(ids->size(), 4u);
  EXPECT_EQ((*ids)[0], "7");
  EXPECT_EQ((*ids)[1], "b");
  EXPECT_EQ((*ids)[2], "3");
  EXPECT_FALSE((*ids)[3].has_value());
  EXPECT_EQ(geojson_feature_ids(R"({"type": "Feature", "id": 1})")->size(), 1u);
  EXPECT_FALSE(geojson_feature_ids("{\"type\": \"Feature\",}").has_value());  // (not strict)
  EXPECT_FALSE(geojson_feature_ids(R"({"type": "Polygon"})").has_value());
}

// ogr2ogr and QGIS write the id as a text field of the properties: feature_id = "2" is the
// feature whose id is "2", not also the third feature (GDAL numbers features 0, 1, 2 when the
// file gives no "id" member), and a file without ids matches no feature_id at all.
TEST(GeoJsonIds, FeatureIdSelectsTheFeatureWithThatIdOnly) {
  const auto dir = test::temp_dir("geojson-ids");
  auto square = [](double x) {
    const std::string a = std::to_string(x), b = std::to_string(x + 10);
    return "{\"type\": \"Polygon\", \"coordinates\": [[[" + a + ", 0], [" + b + ", 0], [" + b +
           ", 10], [" + a + ", 10], [" + a + ", 0]]]}";
  };
  std::string features;
  for (int i = 0; i < 3; ++i)
    features += std::string(i ? "," : "") + "{\"type\": \"Feature\", \"properties\": {\"id\": \"" +
                std::to_string(i + 1) + "\"}, \"geometry\": " + square(100.0 * i) + "}";
  test::spit(dir / "p.geojson",
             "{\"type\": \"FeatureCollection\", \"crs\": {\"type\": \"name\", "
             "\"properties\": {\"name\": \"EPSG:3006\"}}, \"features\": [" +
                 features + "]}");
  auto manifest = [&](const std::string& filter) {
    test::spit(dir / "m.toml",
               "schema_version = 1\ncrs = \"EPSG:3006\"\n\n[[edit]]\nid = \"e\"\nkind = "
               "\"flatten\"\nheight = 1.0\n\n[edit.footprint]\ngeojson = \"p.geojson\"\n" +
                   filter + "\n");
    Diagnostics d;
    Manifest m;
    const bool ok = load_manifest((dir / "m.toml").string(), {}, d, m);
    return std::make_pair(ok ? m : Manifest{}, d.render());
  };
  for (const char* filter : {"feature_id = \"2\"", "feature_id = 2"}) {
    const auto [m, diags] = manifest(filter);
    ASSERT_EQ(m.edits.size(), 1u) << diags;
    const auto& polys = std::get<FlattenEdit>(m.edits[0].body).footprint.polygons;
    ASSERT_EQ(polys.size(), 1u) << filter;
    EXPECT_EQ(polys[0].outer[0][0], 100.0) << filter;  // the second feature's
  }
  const auto [none, diags] = manifest("feature_id = 0");
  EXPECT_TRUE(none.edits.empty());
  EXPECT_NE(diags.find("has no feature with id '0'; its 3 feature(s) have ids '1', '2', '3'"),
            std::string::npos)
      << diags;
}

// A city's manifest: thousands of edits, each selecting its own feature of one file. The file
// is read once (it was read, parsed and scanned again for every edit: 2000 edits took 87 s),
// and each edit still gets exactly its feature. An id that two features share selects neither.
TEST(GeoJsonIds, ThousandsOfEditsOfOneFileEachGetTheirFeature) {
  const auto dir = test::temp_dir("geojson-city");
  constexpr int kN = 3000;
  std::string features, edits;
  for (int i = 0; i < kN; ++i) {
    const std::string x = std::to_string(10 * i), x1 = std::to_string(10 * i + 5);
    features += std::string(i ? "," : "") + "{\"type\": \"Feature\", \"id\": \"b" +
                std::to_string(i) +
                "\", \"geometry\": {\"type\": \"Polygon\", \"coordinates\": [[[" + x + ", 0], [" +
                x1 + ", 0], [" + x1 + ", 5], [" + x + ", 0]]]}}";
    edits += "\n[[edit]]\nid = \"e" + std::to_string(i) +
             "\"\nkind = \"flatten\"\nheight = 1.0\n[edit.footprint]\ngeojson = \"c.geojson\"\n"
             "feature_id = \"b" +
             std::to_string(i) + "\"\n";
  }
  const std::string crs =
      "\"crs\": {\"type\": \"name\", \"properties\": {\"name\": \"EPSG:3006\"}}, ";
  test::spit(dir / "c.geojson",
             "{\"type\": \"FeatureCollection\", " + crs + "\"features\": [" + features + "]}");
  test::spit(dir / "m.toml", "schema_version = 1\ncrs = \"EPSG:3006\"\n" + edits);
  Diagnostics d;
  Manifest m;
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_TRUE(load_manifest((dir / "m.toml").string(), {}, d, m)) << d.render();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(30)) << "a hang guard";
  ASSERT_EQ(m.edits.size(), size_t(kN));
  for (int i = 0; i < kN; i += 97) {
    const auto& polys = std::get<FlattenEdit>(m.edits[size_t(i)].body).footprint.polygons;
    ASSERT_EQ(polys.size(), 1u) << i;
    EXPECT_EQ(polys[0].outer[0][0], 10.0 * i) << i;
  }
  test::spit(dir / "dup.geojson", "{\"type\": \"FeatureCollection\", " + crs + "\"features\": [" +
                                      features + "," +
                                      features.substr(0, features.find("},{") + 1) + "]}");
  test::spit(dir / "d.toml",
             "schema_version = 1\ncrs = \"EPSG:3006\"\n[[edit]]\nid = \"e\"\nkind = "
             "\"flatten\"\nheight = 1.0\n[edit.footprint]\ngeojson = \"dup.geojson\"\n"
             "feature_id = \"b0\"\n");
  Diagnostics dd;
  Manifest md;
  EXPECT_FALSE(load_manifest((dir / "d.toml").string(), {}, dd, md));
  EXPECT_NE(dd.render().find("d.toml:9:14: error: GeoJSON 'dup.geojson' has 2 features with id "
                             "'b0' (features 1, 3001): an id selects one feature"),
            std::string::npos)
      << dd.render();
}

}  // namespace
}  // namespace r3dm
