#include "runtime/inspect.h"

#include <gtest/gtest.h>

#include <functional>
#include <osg/Geode>
#include <osg/Geometry>

#include "runtime/synth/synth.h"
#include "runtime/tile_io.h"
#include "tests/test_util.h"

namespace r3dm {
namespace {

namespace fs = std::filesystem;

// A fresh copy of a small dataset per test, so each test damages its own.
class InspectCheck : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = test::temp_dir(::testing::UnitTest::GetInstance()->current_test_info()->name()) / "ds";
    ASSERT_TRUE(synth(test::small_options(dir)).ok());
    auto d = Dataset::open(dir);
    ASSERT_TRUE(d.ok());
    ds = *d;
    root = ds.info.roots.at(0);
  }
  void modify(const TileKey& file_key, const std::function<void(osg::Node*)>& fn) {
    auto n = read_node(ds.file(file_key));
    ASSERT_TRUE(n.ok());
    fn(n->get());
    ASSERT_TRUE(write_node(**n, ds.file(file_key)).ok());
  }
  std::string check_messages() {
    auto r = inspect(dir, true);
    EXPECT_TRUE(r.ok());
    std::string s;
    for (const Problem& p : r->problems) s += p.file + ": " + p.node + ": " + p.message + "\n";
    return s;
  }
  fs::path dir;
  Dataset ds;
  TileKey root;
};

TEST_F(InspectCheck, MissingChildFile) {
  fs::remove(ds.file(root.child(2)));
  const std::string m = check_messages();
  EXPECT_NE(m.find("does not resolve"), std::string::npos) << m;
  EXPECT_NE(m.find(ds.info.file_path(root)), std::string::npos) << m;
}

TEST_F(InspectCheck, RenamedTransform) {
  const TileKey f = root.child(1), leaf = f.child(2);
  modify(f, [&](osg::Node* n) { find_transforms(n).at(leaf.name())->setName("map_15_1_1"); });
  const std::string m = check_messages();
  EXPECT_NE(m.find("map_15_1_1: transform belongs in"), std::string::npos) << m;
  EXPECT_NE(m.find(leaf.name() + ": descriptor lists a child"), std::string::npos) << m;
}

TEST_F(InspectCheck, MovedBorderVertexIsACrack) {
  const TileKey f = root.child(0), leaf = f.child(0);  // its east neighbour is f.child(1)
  modify(f, [&](osg::Node* n) {
    auto* t = find_transforms(n).at(leaf.name());
    auto* g = t->getChild(0)->asGeode()->getDrawable(0)->asGeometry();
    auto* v = static_cast<osg::Vec3Array*>(g->getVertexArray());
    for (auto& p : *v)
      if (p.x() == 32.0f) {
        p.z() += 0.5f;
        break;
      }
  });
  const std::string m = check_messages();
  EXPECT_NE(m.find("crack with " + f.child(1).name()), std::string::npos) << m;
}

TEST_F(InspectCheck, DescriptorBoxDisagrees) {
  auto d = read_descriptor(ds.descriptor(root.child(3)));
  ASSERT_TRUE(d.ok());
  d->bbox.max[2] += 0.5;
  ASSERT_TRUE(write_descriptor(ds.descriptor(root.child(3)), *d).ok());
  const std::string m = check_messages();
  EXPECT_NE(m.find("descriptor bbox"), std::string::npos) << m;
  EXPECT_NE(m.find("differs from the parent descriptor"), std::string::npos) << m;
}

TEST_F(InspectCheck, TwoGeodesUnderOneTransform) {
  const TileKey f = root.child(1);
  modify(f,
         [&](osg::Node* n) { find_transforms(n).at(f.child(0).name())->addChild(new osg::Geode); });
  const std::string m = check_messages();
  EXPECT_NE(m.find("exactly one child, a Geode"), std::string::npos) << m;
}

TEST_F(InspectCheck, NotADataset) {
  auto r = inspect(dir / "13", true);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("dataset.xml"), std::string::npos);
}

}  // namespace
}  // namespace r3dm
