#include "runtime/root_file.h"

#include <gtest/gtest.h>

#include <osg/PagedLOD>
#include <osgDB/ReadFile>

#include "runtime/synth/synth.h"
#include "runtime/tile_io.h"
#include "tests/test_util.h"

namespace r3dm {
namespace {

namespace fs = std::filesystem;

TEST(RootFile, SynthWritesAGroupOfTheRootTilesWithRelativeNames) {
  const fs::path dir = test::temp_dir("root_file");
  SynthOptions o = test::small_options(dir / "ds");
  ASSERT_TRUE(synth(o).ok());
  auto ds = Dataset::open(dir / "ds");
  ASSERT_TRUE(ds.ok());
  // Move the dataset: root.osgb must not hold the folder it was written in.
  fs::rename(dir / "ds", dir / "moved");
  const fs::path root = dir / "moved" / kRootFileName;
  ASSERT_TRUE(fs::is_regular_file(root));
  auto n = read_node(root);
  ASSERT_TRUE(n.ok()) << n.status().message();
  osg::Group* g = (*n)->asGroup();
  ASSERT_NE(g, nullptr);
  ASSERT_EQ(g->getNumChildren(), ds->info.roots.size());
  for (unsigned i = 0; i < g->getNumChildren(); ++i) {
    auto* plod = dynamic_cast<osg::PagedLOD*>(g->getChild(i));
    ASSERT_NE(plod, nullptr);
    const TileKey& k = ds->info.roots[i];
    EXPECT_EQ(plod->getName(), k.name());
    ASSERT_EQ(plod->getNumFileNames(), 1u);
    EXPECT_EQ(plod->getFileName(0), ds->info.file_path(k));
    EXPECT_FALSE(fs::path(plod->getFileName(0)).is_absolute());
    // osgDB gives the PagedLOD the folder root.osgb was read from, as the pager does.
    EXPECT_EQ(fs::path(plod->getDatabasePath()).lexically_normal(),
              (dir / "moved/").lexically_normal());
    osg::ref_ptr<osg::Node> tile =
        osgDB::readRefNodeFile(plod->getDatabasePath() + plod->getFileName(0));
    ASSERT_TRUE(tile.valid()) << plod->getFileName(0);
    EXPECT_NEAR(plod->getCenter().x(), ds->info.grid.center_x(k), 1e-6);
    EXPECT_GE(plod->getRadius(), 0.70 * ds->info.grid.tile_size(k.level));
    EXPECT_EQ(plod->getMaxRange(0), FLT_MAX);
  }
}

TEST(RootFile, ReplacesAHardLinkWithoutWritingThroughIt) {
  const fs::path dir = test::temp_dir("root_file_link");
  ASSERT_TRUE(synth(test::small_options(dir / "src")).ok());
  fs::create_directories(dir / "staging");
  fs::create_hard_link(dir / "src" / kRootFileName, dir / "staging" / kRootFileName);
  const auto before = test::read_tree(dir / "src");
  auto ds = Dataset::open(dir / "src");
  ASSERT_TRUE(ds.ok());
  DatasetInfo info = ds->info;
  info.extent.max[2] += 100;  // an edit raised the terrain: a different sphere, different bytes
  ASSERT_TRUE(write_root_file(dir / "staging", info).ok());
  EXPECT_EQ(test::read_tree(dir / "src"), before);
  EXPECT_NE(test::read_tree(dir / "staging").at(kRootFileName), before.at(kRootFileName));
}

TEST(RootFile, RefusesADatasetWithoutRoots) {
  const fs::path dir = test::temp_dir("root_file_empty");
  DatasetInfo info;
  EXPECT_FALSE(write_root_file(dir, info).ok());
  EXPECT_FALSE(fs::exists(dir / kRootFileName));
}

}  // namespace
}  // namespace r3dm
