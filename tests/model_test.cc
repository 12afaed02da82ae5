// Model insertion: placement, orientation, per-level simplified copies, terrain untouched,
// models across tile corners, bounds that contain them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <osg/Geode>
#include <osg/Geometry>
#include <osg/MatrixTransform>
#include <osg/PagedLOD>
#include <sstream>

#include "compiler/resolve.h"
#include "compiler/validate.h"
#include "runtime/executor.h"
#include "runtime/inspect.h"
#include "runtime/synth/synth.h"
#include "runtime/tile_io.h"
#include "tests/test_util.h"

namespace r3dm {
namespace {

namespace fs = std::filesystem;

struct Placed {
  std::map<int, size_t> triangles;  // per level, summed over tiles
  std::map<int, size_t> tiles;      // tiles holding a piece, per level
  double x0 = 1e300, y0 = 1e300, z0 = 1e300, x1 = -1e300, y1 = -1e300,
         z1 = -1e300;                         // finest level, world
  std::vector<std::array<double, 3>> finest;  // world vertices at the finest level
  // Per level, the box (x0 y0 z0 x1 y1 z1) of the vertices its triangles use.
  std::map<int, std::array<double, 6>> box;
  double max_normal_error = 0;
};

Placed collect(const fs::path& ds, const std::string& id) {
  Placed p;
  auto info = Dataset::open(ds);
  for (const auto& e : fs::recursive_directory_iterator(ds)) {
    if (e.path().extension() != ".osgb") continue;
    auto n = read_node(e.path());
    for (osg::MatrixTransform* t : find_transforms_all(n->get())) {
      auto k = TileKey::parse(t->getName());
      const osg::Vec3d a = t->getMatrix().getTrans();
      osg::Geode* g = t->getChild(0)->asGeode();
      bool any = false;
      for (unsigned i = 0; i < g->getNumDrawables(); ++i) {
        osg::Geometry* geom = g->getDrawable(i)->asGeometry();
        if (!geom || geom->getName() != "r3dm-edit:" + id) continue;
        any = true;
        const osg::PrimitiveSet* ps = geom->getPrimitiveSet(0);
        p.triangles[k->level] += ps->getNumIndices() / 3;
        const auto* va = static_cast<const osg::Vec3Array*>(geom->getVertexArray());
        auto& b = p.box
                      .try_emplace(k->level, std::array<double, 6>{1e300, 1e300, 1e300, -1e300,
                                                                   -1e300, -1e300})
                      .first->second;
        for (unsigned j = 0; j < ps->getNumIndices(); ++j) {
          const osg::Vec3& q = (*va)[ps->index(j)];
          const double w[3] = {a.x() + q.x(), a.y() + q.y(), a.z() + q.z()};
          for (int c = 0; c < 3; ++c)
            b[c] = std::min(b[c], w[c]), b[c + 3] = std::max(b[c + 3], w[c]);
        }
        if (const auto* nv = dynamic_cast<const osg::Vec3Array*>(geom->getNormalArray()))
          for (const osg::Vec3& q : *nv)
            p.max_normal_error = std::max(p.max_normal_error, std::fabs(double(q.length()) - 1));
        if (k->level != info->info.grid.leaf_level) continue;
        for (const osg::Vec3& q : *static_cast<const osg::Vec3Array*>(geom->getVertexArray())) {
          const double x = a.x() + q.x(), y = a.y() + q.y(), z = a.z() + q.z();
          p.finest.push_back({x, y, z});
          p.x0 = std::min(p.x0, x), p.x1 = std::max(p.x1, x), p.y0 = std::min(p.y0, y),
          p.y1 = std::max(p.y1, y);
          p.z0 = std::min(p.z0, z), p.z1 = std::max(p.z1, z);
        }
      }
      p.tiles[k->level] += any;
    }
  }
  return p;
}

class Models : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(test::temp_dir("models"));
    ASSERT_TRUE(synth(test::small_options(*dir_ / "src")).ok());
    const fs::path models = fs::path(R3DM_SOURCE_DIR) / "edits/models";
    fs::copy_file(models / "arrow_tower.obj", *dir_ / "arrow_tower.obj");
    fs::copy_file(models / "arrow_tower.mtl", *dir_ / "arrow_tower.mtl");
    // The same tower written y-up (OBJ/glTF convention): (x, up, -north).
    std::ifstream in(models / "arrow_tower.obj");
    std::ofstream out(*dir_ / "tower_yup.obj");
    for (std::string line; std::getline(in, line);) {
      if (line.rfind("v ", 0) == 0) {
        double x, y, z;
        std::sscanf(line.c_str(), "v %lf %lf %lf", &x, &y, &z);
        out << "v " << x << " " << z << " " << -y << "\n";
      } else if (line.rfind("mtllib", 0) != 0 && line.rfind("usemtl", 0) != 0) {
        out << line << "\n";
      }
    }
  }
  static void TearDownTestSuite() { delete dir_; }

  static Plan plan(const std::string& edit) {
    Diagnostics d;
    auto p = test::plan_manifest(*dir_ / "m.toml",
                                 "schema_version = 1\ncrs = \"EPSG:3006+5613\"\n\n" + edit,
                                 *dir_ / "src", d);
    EXPECT_TRUE(p) << d.render();
    return *p;
  }
  static fs::path run(const Plan& p, const std::string& name) {
    BuildOptions o;
    o.out = *dir_ / name;
    o.jobs = 2;
    auto r = build(p, o);
    EXPECT_TRUE(r.ok()) << r.status().message();
    return o.out;
  }
  static std::string tower(const std::string& id, double x, double y, double heading,
                           const std::string& extra = "") {
    std::ostringstream s;
    s.precision(12);
    s << "[[edit]]\nid = \"" << id
      << "\"\nkind = \"model\"\nsource = \"arrow_tower.obj\"\nposition = [" << x << ", " << y
      << ", 80.0]\nheading = " << heading << "\nanchor = \"base-center\"\n"
      << extra;
    return s.str();
  }
  static fs::path* dir_;
};
fs::path* Models::dir_ = nullptr;

TEST_F(Models, PlacementAndHeading) {
  const Plan p = plan(tower("east", 536900.0, 6475100.0, 90.0) + "\n" +
                      tower("north", 537000.0, 6475200.0, 0.0));
  const fs::path out = run(p, "heading");
  // The tower spans x -6..16, y -6..6, z 0..30; base-center moves x by -5. At heading 90 the
  // model's +x (its wing) points grid east, at 0 grid north.
  const Placed e = collect(out, "east"), n = collect(out, "north");
  EXPECT_NEAR(e.x0, 536900.0 - 11, 0.01);
  EXPECT_NEAR(e.x1, 536900.0 + 11, 0.01);
  EXPECT_NEAR(e.y0, 6475100.0 - 6, 0.01);
  EXPECT_NEAR(e.y1, 6475100.0 + 6, 0.01);
  EXPECT_NEAR(e.z0, 80.0, 0.01);
  EXPECT_NEAR(e.z1, 110.0, 0.01);
  EXPECT_NEAR(n.y1, 6475200.0 + 11, 0.01);  // the wing tip north
  EXPECT_NEAR(n.x1, 537000.0 + 6, 0.01);
  EXPECT_LT(e.max_normal_error, 1e-5);
  // Every level from the finest to min_level carries a copy, none coarser; counts never grow.
  ASSERT_NE(p.edits[0].as<ModelOp>(), nullptr);
  for (int L = std::get<ModelOp>(p.edits[0].op).min_level; L <= p.info.grid.leaf_level; ++L) {
    ASSERT_TRUE(e.triangles.count(L)) << "level " << L;
    if (L < p.info.grid.leaf_level) {
      EXPECT_LE(e.triangles.at(L), e.triangles.at(L + 1));
    }
  }
  EXPECT_FALSE(e.triangles.count(std::get<ModelOp>(p.edits[0].op).min_level - 1));
  auto r = inspect(out, true);
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r->problems.empty()) << r->problems[0].file << ": " << r->problems[0].message;
}

TEST_F(Models, YUpModelMatchesZUp) {
  std::string y = tower("y", 536900.0, 6475100.0, 30.0, "up_axis = \"y\"\n");
  y.replace(y.find("arrow_tower.obj"), 15, "tower_yup.obj");
  const Placed a = collect(run(plan(tower("z", 536900.0, 6475100.0, 30.0)), "zup"), "z");
  const Placed b = collect(run(plan(y), "yup"), "y");
  EXPECT_NEAR(a.x0, b.x0, 1e-3);
  EXPECT_NEAR(a.x1, b.x1, 1e-3);
  EXPECT_NEAR(a.y0, b.y0, 1e-3);
  EXPECT_NEAR(a.y1, b.y1, 1e-3);
  EXPECT_NEAR(a.z1, b.z1, 1e-3);
}

TEST_F(Models, AcrossATileCornerAndBoundsContainIt) {
  // (536896, 6475072) is the corner of four finest tiles.
  const Plan p = plan(tower("corner", 536896.0 + 5, 6475072.0, 90.0));
  const fs::path out = run(p, "corner");
  const Placed c = collect(out, "corner");
  EXPECT_EQ(c.tiles.at(15), 4u);
  EXPECT_NEAR(c.x0, 536896.0 - 6, 0.01);
  EXPECT_NEAR(c.x1, 536896.0 + 16, 0.01);
  // Every PagedLOD on the way from the root contains the whole model.
  auto info = Dataset::open(out);
  for (int L = info->info.root_level; L < info->info.grid.leaf_level; ++L) {
    const TileKey k = info->info.grid.key_at(L, 536896.0, 6475072.0);
    auto n = read_node(info->file(k));
    ASSERT_TRUE(n.ok());
    auto* plod = dynamic_cast<osg::PagedLOD*>(n->get());
    ASSERT_NE(plod, nullptr);
    for (const auto& v : c.finest) {
      const TileKey vk = info->info.grid.key_at(L, v[0], v[1]);
      if (vk != k) continue;
      const double d = (osg::Vec3d(v[0], v[1], v[2]) - osg::Vec3d(plod->getCenter())).length();
      EXPECT_LE(d, plod->getRadius() + 0.5) << "level " << L;
    }
  }
  auto r = inspect(out, true);
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r->problems.empty()) << r->problems[0].file << ": " << r->problems[0].message;
}

// World vertices of every Geometry below n (its transforms applied), and of every file its
// PagedLODs page in, read as a viewer reads them (file names relative to `dir`, the folder of
// the file holding them); each PagedLOD
// on the way must hold all of its subtree in its bounding sphere: OSG culls it, children and
// all, by that sphere.
void expect_spheres_hold(osg::Node& n, const fs::path& dir, const osg::Matrixd& m,
                         std::vector<osg::Vec3d>& out, size_t& checked) {
  if (auto* plod = dynamic_cast<osg::PagedLOD*>(&n)) {
    std::vector<osg::Vec3d> sub;
    for (unsigned i = 0; i < plod->getNumChildren(); ++i)
      expect_spheres_hold(*plod->getChild(i), dir, m, sub, checked);
    for (unsigned i = 0; i < plod->getNumFileNames(); ++i) {
      if (plod->getFileName(i).empty()) continue;
      const fs::path file =
          (dir / plod->getDatabasePath() / plod->getFileName(i)).lexically_normal();
      auto child = read_node(file);
      ASSERT_TRUE(child.ok()) << file;
      expect_spheres_hold(**child, file.parent_path(), m, sub, checked);
    }
    const osg::Vec3d c = osg::Vec3d(plod->getCenter()) * m;
    double worst = 0;
    for (const osg::Vec3d& v : sub) worst = std::max(worst, (v - c).length());
    EXPECT_LE(worst, double(plod->getRadius()) + 1e-3) << plod->getName();
    ++checked;
    out.insert(out.end(), sub.begin(), sub.end());
    return;
  }
  if (auto* t = dynamic_cast<osg::MatrixTransform*>(&n)) {
    for (unsigned i = 0; i < t->getNumChildren(); ++i)
      expect_spheres_hold(*t->getChild(i), dir, t->getMatrix() * m, out, checked);
    return;
  }
  if (auto* g = n.asGeode()) {
    for (unsigned i = 0; i < g->getNumDrawables(); ++i)
      if (osg::Geometry* geom = g->getDrawable(i)->asGeometry())
        if (const auto* v = dynamic_cast<const osg::Vec3Array*>(geom->getVertexArray()))
          for (const osg::Vec3& q : *v) out.push_back(osg::Vec3d(q) * m);
    return;
  }
  if (osg::Group* gr = n.asGroup())
    for (unsigned i = 0; i < gr->getNumChildren(); ++i)
      expect_spheres_hold(*gr->getChild(i), dir, m, out, checked);
}

// A long model (a 220 m bar across the dataset, each face two long triangles): each triangle
// goes to the tile of its centroid and reaches far past it. Every sphere, root.osgb's too, holds
// what its subtree draws (root.osgb's kept the square's: 560 m of the bar were culled with it).
TEST_F(Models, EveryBoundingSphereHoldsItsSubtree) {
  test::spit(*dir_ / "bar.obj",
             "v -110 -2 0\nv 110 -2 0\nv 110 2 0\nv -110 2 0\nv -110 -2 4\nv 110 -2 4\nv 110 2 "
             "4\nv -110 2 4\nf 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\n"
             "f 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n");
  const Plan p = plan(
      "[[edit]]\nid = \"bar\"\nkind = \"model\"\nsource = \"bar.obj\"\nposition = "
      "[536850.0, 6475100.0, 90.0]\nheading = 35.0\n");
  const fs::path out = run(p, "bar");
  auto root = read_node(out / "root.osgb");
  ASSERT_TRUE(root.ok());
  std::vector<osg::Vec3d> all;
  size_t checked = 0;
  expect_spheres_hold(**root, out, osg::Matrixd::identity(), all, checked);
  EXPECT_GE(checked, 5u);
  const Placed bar = collect(out, "bar");
  EXPECT_GT(bar.x1 - bar.x0, 100.0);  // (the bar is there, and long)
}

// A model at the dataset's edge, partly over finest tiles the dataset lacks (the level-14 tile
// at the edge has its west half only): its triangles there go to the nearest tile it has, so it
// is whole at the finest level as at the coarser ones (it lost 10 of 24 triangles up close).
TEST(ModelsAtTheEdge, WholeOverMissingFinestTiles) {
  const fs::path dir = test::temp_dir("models-edge");
  SynthOptions o = test::small_options(dir / "src");
  o.extent = std::array<double, 4>{536832.0, 6475008.0, 537024.0, 6475264.0};  // 3 leaves wide
  ASSERT_TRUE(synth(o).ok());
  const fs::path models = fs::path(R3DM_SOURCE_DIR) / "edits/models";
  fs::copy_file(models / "arrow_tower.obj", dir / "arrow_tower.obj");
  fs::copy_file(models / "arrow_tower.mtl", dir / "arrow_tower.mtl");
  std::string text = "schema_version = 1\ncrs = \"EPSG:3006+5613\"\n";
  for (auto [id, x] : {std::pair{"edge", 537020.0}, {"inner", 536900.0}})
    text += std::string("\n[[edit]]\nid = \"") + id +
            "\"\nkind = \"model\"\nsource = \"arrow_tower.obj\"\nposition = [" + std::to_string(x) +
            ", 6475100.0, 80.0]\nheading = 90.0\nanchor = \"base-center\"\n";
  Diagnostics d;
  auto p = test::plan_manifest(dir / "m.toml", text, dir / "src", d);
  ASSERT_TRUE(p) << d.render();
  BuildOptions b;
  b.out = dir / "out";
  ASSERT_TRUE(build(*p, b).ok());
  const Placed edge = collect(b.out, "edge"), inner = collect(b.out, "inner");
  const int leaf = p->info.grid.leaf_level;
  ASSERT_TRUE(inner.triangles.count(leaf) && edge.triangles.count(leaf));
  EXPECT_EQ(edge.triangles.at(leaf), inner.triangles.at(leaf));
  EXPECT_EQ(edge.triangles.at(leaf - 1), inner.triangles.at(leaf - 1));
  auto r = inspect(b.out, true);
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r->problems.empty()) << r->problems[0].file << ": " << r->problems[0].message;
}

TEST_F(Models, TerrainUntouchedWithoutClearFootprint) {
  const Plan p = plan(tower("t", 536950.0, 6475130.0, 45.0));
  const fs::path out = run(p, "terrain");
  for (const PlanFile& f : p.files) {
    auto a = read_node(*dir_ / "src" / f.path), b = read_node(out / f.path);
    for (auto& [name, t] : find_transforms(a->get())) {
      auto ma = read_tile_mesh(*t), mb = read_tile_mesh(*find_transforms(b->get()).at(name));
      EXPECT_EQ(ma->xyz, mb->xyz) << name;
      EXPECT_EQ(ma->uv, mb->uv) << name;
      EXPECT_EQ(ma->indices, mb->indices) << name;
    }
  }
}

// The OBJ `obj` placed as edit "pd" (model keys `keys` after its source) on a 4-level
// dataset under temp_dir(name), built; the output folder, or "" after a failure (reported).
fs::path build_tower(const std::string& name, const std::string& obj, const std::string& keys) {
  const fs::path dir = test::temp_dir(name);
  SynthOptions o;
  o.out = dir / "src";
  o.levels = 4;
  o.texture_size = 32;
  o.extent = std::array<double, 4>{536576.0, 6474752.0, 537088.0, 6475264.0};
  if (!synth(o).ok()) {
    ADD_FAILURE() << "synth";
    return {};
  }
  fs::copy_file(obj, dir / "tower.obj");
  Diagnostics d;
  auto p = test::plan_manifest(dir / "m.toml",
                               "schema_version = 1\ncrs = \"EPSG:3006+5613\"\n\n[[edit]]\nid = "
                               "\"pd\"\nkind = \"model\"\nsource = \"tower.obj\"\n" +
                                   keys,
                               o.out, d);
  if (!p) {
    ADD_FAILURE() << d.render();
    return {};
  }
  BuildOptions bo;
  bo.out = dir / "out";
  bo.jobs = 2;
  if (auto r = build(*p, bo); !r.ok()) {
    ADD_FAILURE() << r.status().message();
    return {};
  }
  return bo.out;
}

// A coarse copy stays within its level's error of the model: simplification stops there rather
// than drop part of it (a position-only pass with no bound cut the top 67 m off the 82-triangle
// Part-Dieu LOD2 at levels 12 and 13). Errors double per level from simplify.error.
TEST(ModelsReal, CoarseCopiesKeepTheModelWithinTheirError) {
  const std::string obj = test::shared_data("part_dieu/tour_part_dieu_2.obj");
  if (obj.empty()) GTEST_SKIP() << "../shared/data not present";
  const fs::path out = build_tower(
      "partdieu2", obj,
      "position = [536830.0, 6475010.0, 60.0]\nmin_level = 12\n\n[edit.simplify]\nerror = 0.5\n");
  ASSERT_FALSE(out.empty());
  const Placed pl = collect(out, "pd");
  ASSERT_TRUE(pl.box.count(15));
  for (int L = 12; L <= 14; ++L) {
    ASSERT_TRUE(pl.box.count(L)) << L;
    for (int c = 0; c < 6; ++c)
      EXPECT_NEAR(pl.box.at(L)[size_t(c)], pl.box.at(15)[size_t(c)],
                  0.5 * std::ldexp(1.0, 15 - L) + 1e-3)
          << "level " << L << ", box side " << c;
  }
}

TEST(ModelsReal, PartDieuLevelsHalveDownToMinLevel) {
  const std::string obj = test::shared_data("part_dieu/tour_part_dieu_0.obj");
  if (obj.empty()) GTEST_SKIP() << "../shared/data not present";
  const fs::path out = build_tower("partdieu", obj,
                                   "position = [536830.0, 6475010.0, \"terrain\"]\nanchor = "
                                   "\"base-center\"\nmin_level = 13\n");
  ASSERT_FALSE(out.empty());
  const Placed pl = collect(out, "pd");
  ASSERT_TRUE(pl.triangles.count(15) && pl.triangles.count(14) && pl.triangles.count(13));
  EXPECT_EQ(pl.triangles.count(12), 0u) << "levels coarser than min_level carry no copy";
  EXPECT_GE(pl.triangles.at(15), 1100u);  // LOD0: 1176 faces, split into tiles
  // Lighter per level, as far as each level's error allows (the ratio 0.5 is a target; the
  // error bound wins, so a level keeps more than half where halving would deform the tower).
  EXPECT_LE(pl.triangles.at(14), pl.triangles.at(15) * 3 / 4);
  EXPECT_LE(pl.triangles.at(13), pl.triangles.at(14) * 3 / 4);
  // The placed height range is the model's own z range (z up, metres): nothing rotated it.
  double zmin = 1e300, zmax = -1e300;
  std::ifstream f(obj);
  for (std::string line; std::getline(f, line);)
    if (line.rfind("v ", 0) == 0) {
      double x, y, z;
      std::sscanf(line.c_str(), "v %lf %lf %lf", &x, &y, &z);
      zmin = std::min(zmin, z), zmax = std::max(zmax, z);
    }
  EXPECT_NEAR(pl.z1 - pl.z0, zmax - zmin, 0.01);
  EXPECT_GT(zmax, 157.0);  // the real 158 m skyscraper
  auto r = inspect(out, true);
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r->problems.empty()) << r->problems[0].file << ": " << r->problems[0].message;
}

}  // namespace
}  // namespace r3dm

#include <osg/Image>
#include <osg/Texture2D>
#include <osgDB/WriteFile>

namespace r3dm {
namespace {

// A model with two textured parts: one atlas (one state set) per tile, textures halved per level.
TEST(ModelsTextured, AtlasPerTileAndTexturesHalvePerLevel) {
  const fs::path dir = test::temp_dir("textured");
  ASSERT_TRUE(synth(test::small_options(dir / "src")).ok());
  osg::ref_ptr<osg::Geode> geode = new osg::Geode;
  for (int part = 0; part < 2; ++part) {
    osg::ref_ptr<osg::Image> img = new osg::Image;
    img->allocateImage(64, 64, 1, GL_RGB, GL_UNSIGNED_BYTE);
    std::memset(img->data(), part ? 200 : 40, 64 * 64 * 3);
    img->setFileName(part ? "b.rgb" : "a.rgb");
    osg::ref_ptr<osg::Geometry> g = new osg::Geometry;
    auto* v = new osg::Vec3Array;
    const float x = float(part) * 12.0f;
    v->push_back({x, 0, 0}), v->push_back({x + 10, 0, 0}), v->push_back({x + 10, 0, 10}),
        v->push_back({x, 0, 10});
    g->setVertexArray(v);
    auto* uv = new osg::Vec2Array;
    uv->push_back({0, 0}), uv->push_back({1, 0}), uv->push_back({1, 1}), uv->push_back({0, 1});
    g->setTexCoordArray(0, uv, osg::Array::BIND_PER_VERTEX);
    g->addPrimitiveSet(new osg::DrawArrays(GL_QUADS, 0, 4));
    g->getOrCreateStateSet()->setTextureAttributeAndModes(0, new osg::Texture2D(img.get()),
                                                          osg::StateAttribute::ON);
    geode->addDrawable(g.get());
  }
  ASSERT_TRUE(osgDB::writeNodeFile(*geode, (dir / "sign.osgt").string(),
                                   new osgDB::Options("WriteImageHint=IncludeData")));
  Diagnostics d;
  auto p = test::plan_manifest(
      dir / "m.toml",
      "schema_version = 1\ncrs = \"EPSG:3006+5613\"\n\n[[edit]]\nid = \"sign\"\nkind = \"model\"\n"
      "source = \"sign.osgt\"\nposition = [536900.0, 6475100.0, 80.0]\nmin_level = 13\n",
      dir / "src", d);
  ASSERT_TRUE(p) << d.render();
  BuildOptions o;
  o.out = dir / "out";
  ASSERT_TRUE(build(*p, o).ok());
  std::map<int, int> texture_size;
  for (const auto& e : fs::recursive_directory_iterator(o.out)) {
    if (e.path().extension() != ".osgb") continue;
    auto n = read_node(e.path());
    for (osg::MatrixTransform* t : find_transforms_all(n->get())) {
      auto k = TileKey::parse(t->getName());
      std::set<const osg::StateSet*> states;
      osg::Geode* g = t->getChild(0)->asGeode();
      for (unsigned i = 0; i < g->getNumDrawables(); ++i) {
        osg::Geometry* geom = g->getDrawable(i)->asGeometry();
        if (geom->getName() != "r3dm-edit:sign") continue;
        states.insert(geom->getStateSet());
        const auto* tex = dynamic_cast<const osg::Texture2D*>(
            geom->getStateSet()->getTextureAttribute(0, osg::StateAttribute::TEXTURE));
        ASSERT_NE(tex, nullptr);
        ASSERT_NE(tex->getImage(), nullptr);
        texture_size[k->level] = std::max(texture_size[k->level], tex->getImage()->s());
      }
      EXPECT_LE(states.size(), 1u) << t->getName() << ": both parts should share one atlas";
    }
  }
  ASSERT_TRUE(texture_size.count(15) && texture_size.count(14) && texture_size.count(13));
  // The atlas of the two 64-texel images at the finest level; each coarser level at most half.
  EXPECT_LE(texture_size.at(14) * 2, texture_size.at(15));
  EXPECT_LE(texture_size.at(13) * 2, texture_size.at(14));
}

}  // namespace
}  // namespace r3dm
