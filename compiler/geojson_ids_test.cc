#include "compiler/geojson_ids.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace r3dm
