// synth + inspect end to end: structure, determinism, formats, real rasters, osgDB loading.
#include "runtime/synth/synth.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <osg/PagedLOD>
#include <osgDB/ReadFile>

#include "runtime/crs_name.h"
#include "runtime/dataset.h"
#include "runtime/inspect.h"
#include "runtime/synth/height_source.h"
#include "runtime/tile_io.h"
#include "tests/test_util.h"

namespace r3dm {
namespace {

namespace fs = std::filesystem;

std::string problems_text(const InspectReport& r) {
  std::string s;
  for (const Problem& p : r.problems) s += p.file + " " + p.node + ": " + p.message + "\n";
  return s;
}

// Loads a file and, recursively, every PagedLOD child file, as a pager would; counts files.
size_t load_recursively(const fs::path& file, std::string& errors) {
  osg::ref_ptr<osg::Node> n = osgDB::readRefNodeFile(file.string());
  if (!n) {
    errors += "cannot load " + file.string() + "\n";
    return 0;
  }
  size_t count = 1;
  auto* plod = dynamic_cast<osg::PagedLOD*>(n.get());
  if (!plod) {
    errors += file.string() + ": root is not a PagedLOD\n";
    return count;
  }
  for (unsigned i = 0; i < plod->getNumFileNames(); ++i) {
    if (plod->getFileName(i).empty()) continue;
    // The reader sets the database path to the file's folder, as osgviewer's pager uses it.
    count += load_recursively(fs::path(plod->getDatabasePath()) / plod->getFileName(i), errors);
  }
  return count;
}

class SmallDataset : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(test::temp_dir("small") / "ds");
    auto r = synth(test::small_options(*dir_));
    ASSERT_TRUE(r.ok()) << r.status().message();
    summary_ = new SynthSummary(*r);
  }
  static void TearDownTestSuite() {
    delete dir_;
    delete summary_;
  }
  static fs::path* dir_;
  static SynthSummary* summary_;
};
fs::path* SmallDataset::dir_ = nullptr;
SynthSummary* SmallDataset::summary_ = nullptr;

TEST_F(SmallDataset, InspectCheckPasses) {
  auto r = inspect(*dir_, true);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_TRUE(r->problems.empty()) << problems_text(*r);
  ASSERT_EQ(r->levels.size(), 3u);
  EXPECT_EQ(r->levels.at(15).tiles, 16u);  // 256 m / 64 m = 4 x 4 leaf tiles
  EXPECT_EQ(r->levels.at(14).tiles, 4u);
  EXPECT_EQ(r->levels.at(13).tiles, 1u);
  EXPECT_EQ(r->levels.at(14).files, 4u);
  EXPECT_EQ(r->levels.at(15).files, 0u);  // leaves live in their parents' files
  EXPECT_EQ(r->levels.at(15).vertices, summary_->levels.at(15).vertices);
  EXPECT_EQ(r->info.hcs, "EPSG:3006");
  EXPECT_EQ(r->info.vcs, "EPSG:5613");
}

TEST_F(SmallDataset, LayoutMatchesTheDocumentedOne) {
  auto ds = Dataset::open(*dir_);
  ASSERT_TRUE(ds.ok());
  ASSERT_EQ(ds->info.roots.size(), 1u);
  const TileKey root = ds->info.roots[0];
  EXPECT_EQ(root, ds->info.grid.key_at(13, 536576.0 + 300, 6474752.0 + 300));
  auto node = read_node(ds->file(root));
  ASSERT_TRUE(node.ok());
  auto* plod = dynamic_cast<osg::PagedLOD*>(node->get());
  ASSERT_NE(plod, nullptr);
  EXPECT_EQ(plod->getChild(0)->getName(), root.name());
  EXPECT_EQ(plod->getNumFileNames(), 5u);  // own + 4 children
  EXPECT_EQ(plod->getFileName(1), "../../" + ds->info.file_path(root.child(0)));
  // A file of the level above the leaves holds its four leaf transforms.
  auto leaf_file = read_node(ds->file(root.child(3)));
  ASSERT_TRUE(leaf_file.ok());
  auto ts = find_transforms(leaf_file->get());
  EXPECT_EQ(ts.size(), 5u);
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(ts.count(root.child(3).child(i).name()));
  // Leaf vertices are height samples of the source, at their world positions.
  auto src = make_procedural_source(*test::small_options("x").extent, 1);
  auto mesh = read_tile_mesh(*ts.at(root.child(3).child(0).name()));
  ASSERT_TRUE(mesh.ok());
  ASSERT_GT(mesh->vertex_count(), 4u);
  for (size_t v = 0; v < mesh->vertex_count(); ++v) {
    const double x = mesh->anchor[0] + mesh->xyz[3 * v], y = mesh->anchor[1] + mesh->xyz[3 * v + 1];
    auto z = src->height(x, y);
    ASSERT_TRUE(z.has_value());
    EXPECT_NEAR(mesh->xyz[3 * v + 2], *z, 1e-4);
    EXPECT_NEAR(mesh->uv[2 * v], (mesh->xyz[3 * v] + 32.0) / 64.0, 1e-6);
  }
}

TEST_F(SmallDataset, LoadsFullyThroughOsgDB) {
  auto ds = Dataset::open(*dir_);
  ASSERT_TRUE(ds.ok());
  std::string errors;
  size_t files = 0;
  for (const TileKey& r : ds->info.roots) files += load_recursively(ds->file(r), errors);
  EXPECT_EQ(errors, "");
  EXPECT_EQ(files, 5u);
}

TEST_F(SmallDataset, DeterministicForAnyJobCount) {
  auto o = test::small_options(test::temp_dir("small_j2") / "ds");
  o.jobs = 2;
  ASSERT_TRUE(synth(o).ok());
  const auto a = test::read_tree(*dir_), b = test::read_tree(o.out);
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [name, bytes] : a) {
    ASSERT_TRUE(b.count(name)) << name;
    EXPECT_TRUE(bytes == b.at(name)) << name << " differs between -j1 and -j2";
  }
}

TEST_F(SmallDataset, DescriptorsValidateAgainstTheXsd) {
  const std::string schemas = std::string(R3DM_SOURCE_DIR) + "/schemas/";
  std::string out;
  EXPECT_EQ(test::run("xmllint --noout --schema " + schemas + "dataset.xsd " +
                          (*dir_ / "dataset.xml").string(),
                      &out),
            0)
      << out;
  std::string files;
  for (const auto& e : fs::recursive_directory_iterator(*dir_))
    if (e.path().extension() == ".xml" && e.path().filename() != "dataset.xml")
      files += " " + e.path().string();
  EXPECT_EQ(test::run("xmllint --noout --schema " + schemas + "tile.xsd" + files, &out), 0) << out;
}

TEST(Synth, IveFormatPassesCheck) {
  auto o = test::small_options(test::temp_dir("ive") / "ds");
  o.format = "ive";
  auto s = synth(o);
  ASSERT_TRUE(s.ok()) << s.status().message();
  EXPECT_TRUE(fs::exists(o.out / "14"));
  auto r = inspect(o.out, true);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ(r->info.format, "ive");
  EXPECT_TRUE(r->problems.empty()) << problems_text(*r);
  std::string errors;
  EXPECT_EQ(load_recursively(o.out / r->info.file_path(r->info.roots[0]), errors), 5u);
  EXPECT_EQ(errors, "");
}

TEST(Synth, RefusesToOverwrite) {
  const fs::path base = test::temp_dir("overwrite");
  auto o = test::small_options(base / "ds");
  ASSERT_TRUE(synth(o).ok());
  auto again = synth(o);
  ASSERT_FALSE(again.ok());
  EXPECT_NE(again.status().message().find("already exists"), std::string::npos);
  o.force = true;
  EXPECT_TRUE(synth(o).ok());
  // --force never replaces something that is not a dataset.
  fs::create_directories(base / "precious");
  std::ofstream(base / "precious" / "data.txt") << "keep me";
  o.out = base / "precious";
  auto r = synth(o);
  ASSERT_FALSE(r.ok());
  EXPECT_TRUE(fs::exists(base / "precious" / "data.txt"));
}

TEST(Synth, BadOptionsAreErrors) {
  auto o = test::small_options(test::temp_dir("badopt") / "ds");
  o.texture_size = 100;
  EXPECT_FALSE(synth(o).ok());
  o = test::small_options(o.out);
  o.dem = "/nonexistent/dem.tif";
  auto r = synth(o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("/nonexistent/dem.tif"), std::string::npos);
  o = test::small_options(o.out);
  o.extent = std::array<double, 4>{10, 0, 0, 10};  // xmin > xmax
  EXPECT_FALSE(synth(o).ok());
  o.levels = 1;
  EXPECT_FALSE(synth(o).ok());
  EXPECT_FALSE(fs::exists(o.out));
}

void synth_real(const std::string& dem, const std::string& ortho, const std::string& name,
                InspectReport& out) {
  SynthOptions o;
  o.out = test::temp_dir(name) / "ds";
  o.dem = dem;
  o.ortho = ortho;
  o.texture_size = 64;
  o.jobs = 2;
  auto s = synth(o);
  ASSERT_TRUE(s.ok()) << s.status().message();
  auto r = inspect(o.out, true);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_TRUE(r->problems.empty()) << problems_text(*r);
  std::string errors;
  size_t files = 0;
  for (const TileKey& k : r->info.roots)
    files += load_recursively(o.out / r->info.file_path(k), errors);
  EXPECT_EQ(errors, "");
  size_t expect_files = 0;
  for (const auto& [L, lv] : r->levels) expect_files += lv.files;
  EXPECT_EQ(files, expect_files);
  out = *r;
}

TEST(SynthReal, AutzenFeetWithNodataAndOrtho) {
  const std::string dem = test::shared_data("autzen/autzen_trim_dsm_3ft.tif");
  if (dem.empty()) GTEST_SKIP() << "../shared/data not present";
  InspectReport r;
  synth_real(dem, test::shared_data("autzen/autzen_ortho_clip_1ft.tif"), "autzen", r);
  // EPSG:2994 is in international feet: the dataset is the same projection in metres.
  EXPECT_NE(r.info.hcs.find("LENGTHUNIT[\"metre\",1"), std::string::npos);
  EXPECT_EQ(r.info.hcs.find("LENGTHUNIT[\"foot\""), std::string::npos);
  // ... and its name says so, and where it came from.
  EXPECT_EQ(crs_display_name(r.info.hcs),
            "NAD83(HARN) / Oregon GIC Lambert (metre, converted from EPSG:2994 in foot)");
  // 394 x 188 cells of 3 ft = 360 m x 172 m; coordinates are feet * 0.3048.
  EXPECT_NEAR(r.info.extent.min[0], std::floor(636000 * 0.3048 / 64) * 64, 64.0);
  EXPECT_GE(r.levels.at(15).tiles, 6u * 3u);
  EXPECT_LE(r.levels.at(15).tiles, 7u * 4u);
  // Heights converted from feet: the Autzen stadium area lies about 120 to 160 m above sea level.
  EXPECT_GT(r.info.extent.min[2], 100.0);
  EXPECT_LT(r.info.extent.max[2], 200.0);
}

TEST(SynthReal, IgnLidarCircularNodata) {
  const std::string dem = test::shared_data("ign_lidarhd/ign_lidarhd_dsm_0.5m.tif");
  if (dem.empty()) GTEST_SKIP() << "../shared/data not present";
  InspectReport r;
  synth_real(dem, "", "ign", r);
  EXPECT_EQ(r.info.hcs, "EPSG:2154");
  EXPECT_EQ(r.info.grid_cells, 128);  // 64 m / 0.5 m
  // The data is a disc of radius ~175 m: tiles wholly outside it are skipped.
  const double w = (r.info.extent.max[0] - r.info.extent.min[0]) / 64,
               h = (r.info.extent.max[1] - r.info.extent.min[1]) / 64;
  EXPECT_LT(double(r.levels.at(15).tiles), w * h);
  EXPECT_GT(r.info.extent.min[2], 95.0);
  EXPECT_LT(r.info.extent.max[2], 125.0);
}

}  // namespace
}  // namespace r3dm
