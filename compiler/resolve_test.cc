#include "compiler/resolve.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "compiler/crs.h"
#include "compiler/validate.h"
#include "runtime/dataset.h"
#include "runtime/synth/synth.h"
#include "runtime/tile_io.h"
#include "tests/test_util.h"

namespace r3dm {
namespace {

namespace fs = std::filesystem;

// The small procedural dataset: leaf tiles x 8388..8391, y 101172..101175 (EPSG:3006+5613).
class Resolve : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(test::temp_dir("resolve"));
    ASSERT_TRUE(synth(test::small_options(*dir_ / "ds")).ok());
  }
  static void TearDownTestSuite() { delete dir_; }

  std::optional<Plan> plan(const std::string& body, Diagnostics& d,
                           const std::string& crs = "EPSG:3006+5613") {
    return test::plan_manifest(
        *dir_ / "m.toml", "schema_version = 1\ncrs = \"" + crs + "\"\n\n" + body, *dir_ / "ds", d);
  }
  static fs::path* dir_;
};
fs::path* Resolve::dir_ = nullptr;

const char* kSquare = R"([[edit]]
id = "sq"
kind = "flatten"
height = "min"

[edit.footprint]
polygon = [[536850.0, 6475020.0], [536870.0, 6475020.0], [536870.0, 6475040.0], [536850.0, 6475040.0]]
)";

TEST_F(Resolve, HandCheckedPlan) {
  Diagnostics d;
  auto p = plan(kSquare, d);
  ASSERT_TRUE(p) << d.render();
  ASSERT_EQ(p->edits.size(), 1u);
  const PlanEdit& e = p->edits[0];
  // The square lies inside leaf tile (8388, 101172): 536832 <= x < 536896, 6475008 <= y < 6475072.
  ASSERT_EQ(e.tiles_per_level.size(), 3u);
  EXPECT_EQ(e.tiles_per_level[2], (std::vector<TileKey>{{15, 8388, 101172}}));
  EXPECT_EQ(e.tiles_per_level[1], (std::vector<TileKey>{{14, 4194, 50586}}));
  EXPECT_EQ(e.tiles_per_level[0], (std::vector<TileKey>{{13, 2097, 25293}}));
  ASSERT_EQ(p->files.size(), 2u);
  EXPECT_EQ(p->files[0].path, "13/2097/map_13_2097_25293.osgb");
  EXPECT_EQ(p->files[1].path, "14/4194/map_14_4194_50586.osgb");
  ASSERT_EQ(p->files[1].tiles.size(), 2u);
  EXPECT_EQ(p->files[1].tiles[0].node, "map_14_4194_50586");
  EXPECT_EQ(p->files[1].tiles[1].node,
            "map_15_8388_101172");  // a leaf transform inside its parent's file
  // "min": the lowest finest-level terrain inside, checked against the leaf TIN's own vertices
  // and samples (the target is a surface value, never below every vertex of the area).
  auto node = read_node(*dir_ / "ds" / p->files[1].path);
  ASSERT_TRUE(node.ok());
  auto mesh = read_tile_mesh(*find_transforms(node->get()).at("map_15_8388_101172"));
  ASSERT_TRUE(mesh.ok());
  double lo = 1e9, hi = -1e9;
  for (size_t v = 0; v < mesh->vertex_count(); ++v)
    lo = std::min(lo, double(mesh->xyz[3 * v + 2])),
    hi = std::max(hi, double(mesh->xyz[3 * v + 2]));
  const FlattenOp& f = std::get<FlattenOp>(e.op);
  EXPECT_GE(f.c, lo - 1e-6);
  EXPECT_LE(f.c, hi + 1e-6);
  EXPECT_EQ(f.rule, HeightRule::kMin);
  EXPECT_GE(f.height_samples, 400u);  // 20 m x 20 m at 1 m spacing
  EXPECT_EQ(f.a, 0.0);
  // Stable: the same inputs give the same plan and JSON.
  Diagnostics d2;
  auto q = plan(kSquare, d2);
  ASSERT_TRUE(q);
  EXPECT_EQ(plan_json(*p), plan_json(*q));
  EXPECT_EQ(p->files[1].tiles[1].hash.size(), 64u);
  EXPECT_NE(plan_text(*p).find("total: 1 edit(s), 3 tile(s), 2 file(s)"), std::string::npos)
      << plan_text(*p);
}

TEST_F(Resolve, BlendWidensTheInfluence) {
  Diagnostics d;
  std::string body = kSquare;
  body.insert(body.find("height"), "blend = 30.0\n");
  auto p = plan(body, d);
  ASSERT_TRUE(p) << d.render();
  // The band reaches x = 536900 > 536896, into the east neighbour; west and south neighbours
  // do not exist in this dataset, and the band may hang over the dataset's edge silently.
  EXPECT_EQ(p->edits[0].tiles_per_level[2],
            (std::vector<TileKey>{{15, 8388, 101172}, {15, 8389, 101172}}));
  EXPECT_EQ(d.warning_count(), 0u) << d.render();
}

// Coordinates given in RT90 (EPSG:3021) and WGS 84 (EPSG:4326) land where cs2cs puts them.
TEST_F(Resolve, ForeignCrsMatchesCs2cs) {
  // cs2cs reads and prints in each CRS's official axis order: RT90 and SWEREF 99 TM northing
  // first, WGS 84 latitude first; manifests are always easting / longitude first.
  auto cs2cs = [](const std::string& from, const std::string& to, double first, double second) {
    std::string out;
    std::ostringstream cmd;
    cmd.precision(17);
    cmd << "echo '" << first << " " << second << "' | cs2cs -f %.10f " << from << " " << to;
    test::run(cmd.str(), &out);
    std::istringstream in(out);
    double a = 0, b = 0;
    in >> a >> b;
    return std::array<double, 2>{a, b};
  };
  const double sweref[3][2] = {{536850.0, 6475020.0}, {536870.0, 6475020.0}, {536870.0, 6475040.0}};
  for (const std::string crs : {"EPSG:3021", "EPSG:4326"}) {
    std::ostringstream poly;
    poly.precision(17);
    std::vector<std::array<double, 2>> want;
    for (const auto& p : sweref) {
      const auto f =
          cs2cs("EPSG:3006", crs, p[1], p[0]);  // somewhere near the corner, in the foreign CRS
      const double x = f[1], y = f[0];          // easting / longitude first
      poly << (want.empty() ? "" : ", ") << "[" << x << ", " << y << "]";
      const auto back = cs2cs(crs, "EPSG:3006", y, x);  // where cs2cs puts exactly that input
      want.push_back({back[1], back[0]});
    }
    Diagnostics d;
    auto p =
        plan("[[edit]]\nid = \"t\"\nkind = \"offset\"\ndz = 1.0\n\n[edit.footprint]\npolygon = [" +
                 poly.str() + "]\n",
             d, crs);
    ASSERT_TRUE(p) << crs << ": " << d.render();
    const auto& ring = p->edits[0].polygons[0].outer;
    ASSERT_EQ(ring.size(), 3u);
    for (const auto& w : want) {
      bool found = false;
      for (const auto& got : ring)
        found = found || (std::fabs(got[0] - w[0]) < 1e-3 && std::fabs(got[1] - w[1]) < 1e-3);
      EXPECT_TRUE(found) << crs << ": cs2cs gives (" << w[0] << ", " << w[1]
                         << "), the plan has no vertex within 1 mm";
    }
  }
}

// A flatten height far beyond the dataset's heights is most often feet taken for metres.
TEST_F(Resolve, AHeightFarBeyondTheDatasetsIsAWarning) {
  const std::string edit =
      "[[edit]]\nid = \"pad\"\nkind = \"flatten\"\nheight = H\n\n[edit.footprint]\npolygon = "
      "[[536900.0, 6475100.0], [536950.0, 6475100.0], [536950.0, 6475150.0]]\n";
  auto with = [&](const std::string& h) {
    std::string t = edit;
    t.replace(t.find('H'), 1, h);
    return t;
  };
  Diagnostics far, near;
  EXPECT_TRUE(plan(with("1000.0"), far));
  EXPECT_NE(far.render().find("above the dataset's heights"), std::string::npos) << far.render();
  EXPECT_NE(far.render().find("units = \"ft\""), std::string::npos) << far.render();
  EXPECT_TRUE(plan(with("75.0"), near));
  EXPECT_EQ(near.warning_count(), 0u) << near.render();
}

TEST_F(Resolve, WhollyOutsideIsAnErrorPartlyAWarning) {
  Diagnostics d;
  auto p = plan(
      "[[edit]]\nid = \"far\"\nkind = \"offset\"\ndz = 1.0\n\n[edit.footprint]\npolygon = [[0.0, "
      "0.0], [10.0, 0.0], [10.0, 10.0]]\n",
      d);
  EXPECT_FALSE(p);
  EXPECT_NE(d.render().find("m.toml:4:1: error: edit 'far' lies wholly outside the dataset"),
            std::string::npos)
      << d.render();
  // The dataset's own coordinates under another CRS's name (a manifest copied from elsewhere):
  // the error says that read as the dataset's CRS they would lie inside.
  Diagnostics d1;
  EXPECT_FALSE(
      plan("[[edit]]\nid = \"copied\"\nkind = \"offset\"\ndz = 1.0\n\n[edit.footprint]\npolygon = "
           "[[536900.0, 6475100.0], [536950.0, 6475100.0], [536950.0, 6475150.0]]\n",
           d1, "EPSG:2154"));
  EXPECT_NE(d1.render().find("instead of EPSG:2154, the coordinates would lie inside: is the crs "
                             "right?"),
            std::string::npos)
      << d1.render();
  Diagnostics d2;
  p = plan(
      "[[edit]]\nid = \"edge\"\nkind = \"offset\"\ndz = 1.0\n\n[edit.footprint]\npolygon = "
      "[[536800.0, 6475020.0], [536850.0, 6475020.0], [536850.0, 6475040.0]]\n",
      d2);
  EXPECT_TRUE(p) << d2.render();
  EXPECT_NE(d2.render().find("warning: edit 'edge' lies partly outside the dataset"),
            std::string::npos)
      << d2.render();
}

TEST_F(Resolve, ConflictingOverlapsWarnWithBothPositions) {
  Diagnostics d;
  std::string two = kSquare;
  two +=
      "\n[[edit]]\nid = \"sq2\"\nkind = \"flatten\"\nheight = 10.0\n\n[edit.footprint]\npolygon = "
      "[[536860.0, 6475030.0], [536880.0, 6475030.0], [536880.0, 6475050.0]]\n";
  auto p = plan(two, d);
  ASSERT_TRUE(p) << d.render();
  const std::string r = d.render();
  EXPECT_NE(r.find("m.toml:12:1: warning: 'sq2' flattens ground that 'sq' also flattens"),
            std::string::npos)
      << r;
  EXPECT_NE(r.find("m.toml:4:1: note: 'sq' is here"), std::string::npos) << r;
}

// A city's footprints touch (a shared wall, a shared corner): that is no overlap to warn about.
TEST_F(Resolve, TouchingFootprintsDoNotWarn) {
  Diagnostics d;
  std::string three = kSquare;
  for (const char* poly : {"[[536870.0, 6475020.0], [536890.0, 6475020.0], [536890.0, "
                           "6475040.0], [536870.0, 6475040.0]]",  // a shared edge
                           "[[536870.0, 6475040.0], [536880.0, 6475040.0], [536880.0, "
                           "6475050.0], [536870.0, 6475050.0]]"})  // a shared corner
    three += "\n[[edit]]\nid = \"n" + std::to_string(three.size()) +
             "\"\nkind = \"flatten\"\nheight = 10.0\n\n[edit.footprint]\npolygon = " + poly + "\n";
  auto p = plan(three, d);
  ASSERT_TRUE(p) << d.render();
  EXPECT_EQ(d.render().find("also flattens"), std::string::npos) << d.render();
}

// The same footprint twice (short edges: a 64-gon of 5 m), at two heights: that overlaps.
TEST_F(Resolve, TheSameFootprintTwiceWarns) {
  std::string ring;
  for (int i = 0; i < 64; ++i)
    ring += (i ? ", [" : "[") + std::to_string(536860.0 + 5 * std::cos(i * M_PI / 32)) + ", " +
            std::to_string(6475030.0 + 5 * std::sin(i * M_PI / 32)) + "]";
  std::string two;
  for (const char* h : {"100.0", "105.0"})
    two += std::string("[[edit]]\nid = \"c") + h[2] + "\"\nkind = \"flatten\"\nheight = " + h +
           "\n\n[edit.footprint]\npolygon = [" + ring + "]\n\n";
  Diagnostics d;
  auto p = plan(two, d);
  ASSERT_TRUE(p) << d.render();
  EXPECT_NE(d.render().find("also flattens"), std::string::npos) << d.render();
}

TEST_F(Resolve, VerticalDatumWithoutTransformationIsAnError) {
  std::string ll;
  test::run("echo '6475030 536860' | cs2cs -f %.9f EPSG:3006 EPSG:4326", &ll);
  std::istringstream in(ll);
  double lat = 0, lon = 0;
  in >> lat >> lon;
  std::ostringstream poly;
  poly.precision(12);
  poly << "[[" << lon << ", " << lat << "], [" << lon + 1e-4 << ", " << lat << "], [" << lon + 1e-4
       << ", " << lat + 1e-4 << "]]";
  Diagnostics d;
  auto p = plan(
      "[[edit]]\nid = \"h\"\nkind = \"flatten\"\nheight = 100.0\n\n[edit.footprint]\npolygon = " +
          poly.str() + "\n",
      d, "EPSG:4979");
  // Ellipsoidal heights need the SWEN17 geoid grid to become RH2000 heights; without it,
  // PROJ would silently drop the ~30 m geoid separation: refuse instead.
  std::string out;
  const bool grid = test::run(
                        "projinfo -s EPSG:4979 -t EPSG:3006+5613 --spatial-test intersects 2>&1 | "
                        "grep -q 'at least one grid missing'",
                        &out) != 0;
  if (grid) GTEST_SKIP() << "the geoid grid is installed here";
  EXPECT_FALSE(p);
  EXPECT_NE(d.render().find("PROJ cannot transform heights from 'ellipsoidal' to 'RH2000 height'"),
            std::string::npos)
      << d.render();
}

// A flatten height in a geographic 3-D CRS is turned into the dataset's heights at the
// footprint's centroid in that CRS (it was looked up at the dataset coordinates read as degrees,
// so PROJ failed, or would read the geoid at the wrong place): here EGM96, whose grid proj-data
// holds, against PROJ's own transformation of the centroid.
TEST_F(Resolve, AGeographicHeightIsTakenAtTheFootprint) {
  const fs::path ds = test::fresh_copy(*dir_ / "ds", *dir_ / "egm96");
  std::string xml = test::slurp(ds / "dataset.xml");
  xml.replace(xml.find("<vcs>EPSG:5613</vcs>"), 20, "<vcs>EPSG:5773</vcs>");
  test::spit(ds / "dataset.xml", xml);
  std::string err;
  auto to_ll = CrsTransform::create("EPSG:3006", "EPSG:4326", &err);
  auto to_ds = CrsTransform::create("EPSG:4979", "EPSG:3006+5773", &err, false);
  if (!to_ds) GTEST_SKIP() << "no EGM96 grid here: " << err;
  std::vector<std::array<double, 3>> c{{536860, 6475030, 0}};
  ASSERT_TRUE(to_ll->apply(c, &err)) << err;
  const double lon = c[0][0], lat = c[0][1];
  std::ostringstream poly;
  poly.precision(12);
  poly << "[[" << lon - 1e-4 << ", " << lat - 1e-4 << "], [" << lon + 1e-4 << ", " << lat - 1e-4
       << "], [" << lon + 1e-4 << ", " << lat + 1e-4 << "], [" << lon - 1e-4 << ", " << lat + 1e-4
       << "]]";
  Diagnostics d;
  auto p = test::plan_manifest(*dir_ / "g.toml",
                               "schema_version = 1\ncrs = \"EPSG:4979\"\n\n[[edit]]\nid = "
                               "\"h\"\nkind = \"flatten\"\nheight = 100.0\n\n[edit.footprint]\n"
                               "polygon = " +
                                   poly.str() + "\n",
                               ds, d);
  ASSERT_TRUE(p) << d.render();
  std::vector<std::array<double, 3>> h{{lon, lat, 100.0}};
  ASSERT_TRUE(to_ds->apply(h, &err)) << err;
  EXPECT_NEAR(std::get<FlattenOp>(p->edits[0].op).c, h[0][2], 0.01);
  EXPECT_GT(std::fabs(h[0][2] - 100.0), 10) << "EGM96 lies some 30 m above the ellipsoid there";
}

// A manifest of GeoJSON footprints alone validates without a crs (each file places its own
// polygons), but its heights need one: the plan says so and suggests the dataset's.
TEST_F(Resolve, NoCrsSaysWhatItIsForAndSuggestsTheDatasets) {
  test::spit(*dir_ / "sq.geojson",
             R"({"type": "Feature", "crs": {"type": "name", "properties": {"name": "EPSG:3006"}},
"geometry": {"type": "Polygon", "coordinates": [[[536860, 6475030], [536880, 6475030],
[536880, 6475050], [536860, 6475030]]]}})");
  Diagnostics d;
  EXPECT_FALSE(test::plan_manifest(*dir_ / "nocrs.toml",
                                   "schema_version = 1\n\n[[edit]]\nid = \"g\"\nkind = "
                                   "\"flatten\"\nheight = 70.0\n[edit.footprint]\ngeojson = "
                                   "\"sq.geojson\"\n",
                                   *dir_ / "ds", d));
  EXPECT_NE(d.render().find("the manifest has no 'crs', the CRS of its heights and positions"),
            std::string::npos)
      << d.render();
  EXPECT_NE(d.render().find("e.g. the dataset's: crs = \"EPSG:3006+EPSG:5613\""), std::string::npos)
      << d.render();
}

TEST_F(Resolve, HorizontalOnlyCrsWarnsAboutAssumedHeights) {
  Diagnostics d;
  auto p = plan(std::string(kSquare).replace(std::string(kSquare).find("\"min\""), 5, "70.0"), d,
                "EPSG:3006");
  ASSERT_TRUE(p) << d.render();
  EXPECT_NE(d.render().find("has no vertical part: this height is taken as EPSG:5613"),
            std::string::npos)
      << d.render();
  EXPECT_DOUBLE_EQ(std::get<FlattenOp>(p->edits[0].op).c, 70.0);
}

TEST_F(Resolve, ModelHeadingInGeographicCrsUsesMeridianConvergence) {
  fs::copy_file(fs::path(R3DM_SOURCE_DIR) / "edits/models/arrow_tower.obj", *dir_ / "tower.obj",
                fs::copy_options::overwrite_existing);
  fs::copy_file(fs::path(R3DM_SOURCE_DIR) / "edits/models/arrow_tower.mtl",
                *dir_ / "arrow_tower.mtl", fs::copy_options::overwrite_existing);
  std::string out;
  test::run("echo '6475100 536900' | cs2cs -f %.10f EPSG:3006 EPSG:4326", &out);
  std::istringstream in(out);
  double lat = 0, lon = 0;
  in >> lat >> lon;
  std::ostringstream body;
  body.precision(12);
  body << "[[edit]]\nid = \"m\"\nkind = \"model\"\nsource = \"tower.obj\"\nposition = [" << lon
       << ", " << lat << ", \"terrain\"]\nheading = 0.0\n";
  Diagnostics d;
  auto p = plan(body.str(), d, "EPSG:4326");
  ASSERT_TRUE(p) << d.render();
  const ModelOp& e = std::get<ModelOp>(p->edits[0].op);
  EXPECT_NEAR(e.position[0], 536900, 1e-3);
  EXPECT_NEAR(e.position[1], 6475100, 1e-3);
  // SWEREF 99 TM's central meridian is 15 E: at 15.64 E, 58.4 N true north lies
  // (15.64 - 15) * sin(58.4) = 0.55 degrees west of grid north... so a true heading of 0 is
  // a grid heading of about -0.55 degrees.
  const double gamma = (lon - 15.0) * std::sin(lat * M_PI / 180);
  EXPECT_NEAR(e.grid_heading, -gamma, 0.01);
  EXPECT_TRUE(e.z_from_terrain);
}

}  // namespace
}  // namespace r3dm

namespace r3dm {
namespace {

// Every example in edits/ plans on the demo dataset (the one ./dev demo makes).
TEST(ResolveExamples, EveryExamplePlansOnTheDemoDataset) {
  const fs::path dir = test::temp_dir("demo_plan");
  SynthOptions o;
  o.out = dir / "demo";
  o.jobs = 2;
  o.texture_size = 32;
  auto made = synth(o);
  ASSERT_TRUE(made.ok()) << made.status().message();
  size_t n = 0;
  for (const auto& e : fs::directory_iterator(fs::path(R3DM_SOURCE_DIR) / "edits")) {
    if (e.path().extension() != ".toml" && e.path().extension() != ".xml") continue;
    Diagnostics d;
    Manifest m;
    ASSERT_TRUE(load_manifest(e.path().string(), {}, d, m)) << d.render();
    auto p = resolve(m, o.out.string(), d);
    ASSERT_TRUE(p) << e.path() << "\n" << d.render();
    EXPECT_FALSE(p->files.empty());
    for (const PlanFile& f : p->files) EXPECT_TRUE(fs::exists(o.out / f.path)) << f.path;
    ++n;
  }
  EXPECT_GE(n, 8u);
}

}  // namespace
}  // namespace r3dm

namespace r3dm {
namespace {

// dataset.xml may list its roots in any order: every root is found.
TEST(ResolveRoots, RootsInAnyOrder) {
  const fs::path dir = test::temp_dir("roots-order");
  SynthOptions o = test::small_options(dir / "ds");
  o.extent = std::array<double, 4>{536576.0, 6474752.0, 536576.0 + 512, 6474752.0 + 512};
  ASSERT_TRUE(synth(o).ok());
  auto ds = Dataset::open(dir / "ds");
  ASSERT_TRUE(ds.ok());
  ASSERT_GE(ds->info.roots.size(), 2u);
  // The roots written in reverse.
  std::string xml = test::slurp(dir / "ds/dataset.xml");
  std::vector<std::string> lines;
  for (const TileKey& k : ds->info.roots) lines.push_back("<tile>" + k.name() + "</tile>");
  for (size_t i = 0; i < lines.size(); ++i) {
    const size_t at = xml.find(lines[i]);
    ASSERT_NE(at, std::string::npos) << lines[i];
    xml.replace(at, lines[i].size(), "@" + std::to_string(i) + "@");
  }
  for (size_t i = 0; i < lines.size(); ++i) {
    const std::string mark = "@" + std::to_string(i) + "@";
    xml.replace(xml.find(mark), mark.size(), lines[lines.size() - 1 - i]);
  }
  fs::remove(dir / "ds/dataset.xml");
  test::spit(dir / "ds/dataset.xml", xml);
  // One small flatten in the last root's square (the first one listed now).
  const TileKey last = ds->info.roots.back();
  const TileGrid& g = ds->info.grid;
  const double x = g.center_x(last), y = g.center_y(last);
  char edit[512];
  std::snprintf(edit, sizeof edit,
                "schema_version = 1\ncrs = \"EPSG:3006+5613\"\n\n[[edit]]\nid = \"a\"\nkind = "
                "\"offset\"\ndz = 1.0\nfootprint = { polygon = [[%.1f, %.1f], [%.1f, %.1f], "
                "[%.1f, %.1f]] }\n",
                x, y, x + 10, y, x, y + 10);
  Diagnostics d;
  auto p = test::plan_manifest(dir / "m.toml", edit, dir / "ds", d);
  ASSERT_TRUE(p) << d.render();
  EXPECT_EQ(d.render().find("outside"), std::string::npos) << d.render();
}

}  // namespace
}  // namespace r3dm
