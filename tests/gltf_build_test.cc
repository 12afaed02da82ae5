// A textured GLB through the whole pipeline: validate, plan, build, inspect --check; the model
// stands up (glTF is +y up, the default up_axis for .glb) and keeps its texture.
#include <gtest/gtest.h>

#include <filesystem>
#include <osg/Geode>
#include <osg/Geometry>
#include <osg/MatrixTransform>
#include <osg/Texture2D>

#include "runtime/executor.h"
#include "runtime/inspect.h"
#include "runtime/tile_io.h"
#include "tests/test_util.h"

namespace r3dm {
namespace {

namespace fs = std::filesystem;

TEST(GltfBuild, TexturedGlbIsBakedStandingUpWithItsTexture) {
  const fs::path dir = test::temp_dir("gltf_build");
  ASSERT_TRUE(synth(test::small_options(dir / "src")).ok());
  // The 2 m x 2 m textured quad of runtime/gltf_io_test.cc (kept identical to it by that test),
  // lying in the glTF x-y plane: with up_axis y it stands in the x-z plane.
  fs::copy_file(fs::path(R3DM_SOURCE_DIR) / "tests/fuzz/corpus/gltf/house.glb", dir / "house.glb");
  Diagnostics d;
  auto p = test::plan_manifest(
      dir / "m.toml",
      "schema_version = 1\ncrs = \"EPSG:3006+5613\"\n\n[[edit]]\nid = \"h\"\nkind = \"model\"\n"
      "source = \"house.glb\"\nposition = [536900.0, 6475100.0, 80.0]\n",
      dir / "src", d);
  ASSERT_TRUE(p) << d.render();
  BuildOptions o;
  o.out = dir / "out";
  auto r = build(*p, o);
  ASSERT_TRUE(r.ok()) << r.status().message();
  auto check = inspect(o.out, true);
  ASSERT_TRUE(check.ok());
  EXPECT_TRUE(check->problems.empty()) << check->problems.front().message;
  double zmin = 1e300, zmax = -1e300, xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  bool textured = false;
  for (const auto& e : fs::recursive_directory_iterator(o.out)) {
    if (e.path().extension() != ".osgb" || e.path().filename() == "root.osgb") continue;
    auto n = read_node(e.path());
    ASSERT_TRUE(n.ok());
    for (osg::MatrixTransform* t : find_transforms_all(n->get())) {
      if (t->getName().rfind("map_15_", 0) != 0) continue;
      osg::Geode* g = t->getChild(0)->asGeode();
      for (unsigned i = 0; i < g->getNumDrawables(); ++i) {
        osg::Geometry* geom = g->getDrawable(i)->asGeometry();
        if (!geom || geom->getName() != "r3dm-edit:h") continue;
        const osg::Vec3d anchor = t->getMatrix().getTrans();
        for (const osg::Vec3& v : *static_cast<const osg::Vec3Array*>(geom->getVertexArray())) {
          zmin = std::min(zmin, anchor.z() + v.z()), zmax = std::max(zmax, anchor.z() + v.z());
          xmin = std::min(xmin, anchor.x() + v.x()), xmax = std::max(xmax, anchor.x() + v.x());
          ymin = std::min(ymin, anchor.y() + v.y()), ymax = std::max(ymax, anchor.y() + v.y());
        }
        const auto* tex = dynamic_cast<const osg::Texture2D*>(
            geom->getStateSet()->getTextureAttribute(0, osg::StateAttribute::TEXTURE));
        textured = textured || (tex && tex->getImage() && tex->getImage()->s() > 0);
      }
    }
  }
  ASSERT_LT(zmin, zmax) << "no geometry of the model at the finest level";
  EXPECT_NEAR(zmin, 80.0, 0.01);
  EXPECT_NEAR(zmax, 82.0, 0.01);  // glTF +y (2 m) became +z
  // No heading: as modelled (heading 90: the model's +x, its 2 m width, 10..12 m from its
  // origin, points grid east), so the standing quad spans x + 10 .. x + 12 and is flat in y.
  EXPECT_NEAR(ymax - ymin, 0.0, 0.01);
  EXPECT_NEAR(xmin, 536900.0 + 10, 0.01);
  EXPECT_NEAR(xmax, 536900.0 + 12, 0.01);
  EXPECT_TRUE(textured);
}

}  // namespace
}  // namespace r3dm
