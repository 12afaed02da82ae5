// The sculpt workflow: select, extract, a scripted "modelling tool", patch, propagate.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <osg/Geode>
#include <osg/Geometry>
#include <osgDB/ReadFile>
#include <osgDB/WriteFile>
#include <sstream>

#include "compiler/resolve.h"
#include "compiler/select.h"
#include "compiler/validate.h"
#include "runtime/executor.h"
#include "runtime/extract.h"
#include "runtime/inspect.h"
#include "runtime/synth/synth.h"
#include "runtime/tile_io.h"
#include "tests/sculpt_tool.h"
#include "tests/test_util.h"

namespace r3dm {
namespace {

namespace fs = std::filesystem;

class Sculpt : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(test::temp_dir("sculpt"));
    ASSERT_TRUE(synth(test::small_options(*dir_ / "src")).ok());
  }
  static void TearDownTestSuite() { delete dir_; }
  // Extract the four tiles around (536960, 6475136) into `file`; returns the origin.
  static std::array<double, 3> do_extract(const fs::path& file) {
    auto ds = Dataset::open(*dir_ / "src");
    Diagnostics d;
    std::vector<PlanPolygon> area;
    EXPECT_TRUE(selection_area({536900, 6475100, 537020, 6475170}, "", "", ds->info, area, d))
        << d.render();
    std::vector<TileKey> leaves;
    for (const TileChain& c : select_tiles(*ds, area)) leaves.push_back(c.leaf);
    EXPECT_EQ(leaves.size(), 4u);
    auto r = extract(*ds, leaves, file);
    EXPECT_TRUE(r.ok()) << r.status().message();
    return r->origin;
  }
  static std::optional<Plan> plan(const std::string& source, const std::array<double, 3>& origin,
                                  Diagnostics& d) {
    std::ostringstream f;
    f.precision(17);
    f << "schema_version = 1\ncrs = \"EPSG:3006+5613\"\n\n[[edit]]\nid = \"sculpt\"\nkind = "
         "\"patch\"\n"
      << "source = \"" << source << "\"\norigin = [" << origin[0] << ", " << origin[1] << ", "
      << origin[2] << "]\n";
    return test::plan_manifest(*dir_ / "p.toml", f.str(), *dir_ / "src", d);
  }
  static fs::path* dir_;
};
fs::path* Sculpt::dir_ = nullptr;

TEST_F(Sculpt, SelectListsEveryLevel) {
  auto ds = Dataset::open(*dir_ / "src");
  Diagnostics d;
  std::vector<PlanPolygon> area;
  ASSERT_TRUE(selection_area({536850, 6475020, 536870, 6475040}, "", "", ds->info, area, d));
  const auto chains = select_tiles(*ds, area);
  ASSERT_EQ(chains.size(), 1u);
  EXPECT_EQ(chains_text(chains),
            "map_15_8388_101172:  14/4194/map_14_4194_50586.osgb#map_15_8388_101172  "
            "14/4194/map_14_4194_50586.osgb#map_14_4194_50586  "
            "13/2097/map_13_2097_25293.osgb#map_13_2097_25293\n1 finest tile(s)\n");
}

TEST_F(Sculpt, RoundTripOfAnUnmodifiedExtractIsIdentity) {
  for (const std::string ext : {".osgt", ".flt", ".obj"}) {
    const auto origin = do_extract(*dir_ / ("same" + ext));
    Diagnostics d;
    auto p = plan("same" + ext, origin, d);
    ASSERT_TRUE(p) << d.render();
    BuildOptions o;
    o.out = *dir_ / ("rt" + ext);
    ASSERT_TRUE(build(*p, o).ok());
    auto a = test::read_tree(*dir_ / "src"), b = test::read_tree(o.out);
    b.erase("r3dm-edit.lock");
    b.erase("r3dm-edit.explain.json");
    b.erase("r3dm-edit.explain.json");
    EXPECT_TRUE(a == b) << ext << ": the round trip changed the dataset";
  }
}

TEST_F(Sculpt, SculptPropagatesToEveryLevelWithoutCracks) {
  for (const std::string ext : {".flt", ".obj"}) {
    const auto origin = do_extract(*dir_ / ("base" + ext));
    // A 6 m deep bowl of radius 60 m around the corner the four extracted tiles share: the
    // borders between them move (the same way on both sides), the block's outer border not.
    test::sculpt(*dir_ / ("base" + ext), *dir_ / ("bowl" + ext), 0, 0, 60, 6);
    Diagnostics d;
    auto p = plan("bowl" + ext, origin, d);
    ASSERT_TRUE(p) << d.render();
    BuildOptions o;
    o.out = *dir_ / ("sculpted" + ext);
    o.jobs = 2;
    auto r = build(*p, o);
    ASSERT_TRUE(r.ok()) << r.status().message();
    auto rep = inspect(o.out, true);
    ASSERT_TRUE(rep.ok());
    EXPECT_TRUE(rep->problems.empty())
        << ext << ": " << rep->problems[0].file << " " << rep->problems[0].message;
    // Every level is lower at the bowl's centre than before.
    auto before = Dataset::open(*dir_ / "src"), after = Dataset::open(o.out);
    const double x = origin[0], y = origin[1];
    int levels_checked = 0;
    for (int L = before->info.root_level; L <= before->info.grid.leaf_level; ++L) {
      const TileKey k = before->info.grid.key_at(L, x, y);
      auto surface = [&](const Dataset& ds) {
        auto n = read_node(ds.file(ds.info.file_key(k)));
        auto m = read_tile_mesh(*find_transforms(n->get()).at(k.name()));
        // The vertex nearest the bowl's centre.
        double best = 1e300, z = 0;
        for (size_t v = 0; v < m->vertex_count(); ++v) {
          const double dd =
              std::hypot(m->anchor[0] + m->xyz[3 * v] - x, m->anchor[1] + m->xyz[3 * v + 1] - y);
          if (dd < best) best = dd, z = m->xyz[3 * v + 2];
        }
        return std::make_pair(best, z);
      };
      const auto b = surface(*before), a = surface(*after);
      if (b.first < 40) {
        EXPECT_LT(a.second, b.second - 0.5) << ext << " level " << L;
        ++levels_checked;
      }
    }
    EXPECT_GE(levels_checked, 2) << "the finest and at least one coarser level";
    EXPECT_GT(r->vertices_moved, 0u) << "coarser vertices followed the sculpt";
  }
}

TEST_F(Sculpt, MovedBorderIsRefused) {
  const auto origin = do_extract(*dir_ / "b.osgt");
  // x = -64 is the west edge of the extract: its neighbours were not extracted.
  test::sculpt(*dir_ / "b.osgt", *dir_ / "b2.osgt", 30, 30, 10, 1, -64.0);
  Diagnostics d;
  auto p = plan("b2.osgt", origin, d);
  ASSERT_TRUE(p) << d.render();
  BuildOptions o;
  o.out = *dir_ / "refused";
  auto r = build(*p, o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("patch moves border vertices of"), std::string::npos)
      << r.status().message();
  EXPECT_FALSE(fs::exists(o.out));
}

// What a modelling tool can do to a sculpt that leaves no TIN over the square: each is refused
// with the tile named, and nothing is published (each was once built and published, exit 0).
TEST_F(Sculpt, FoldsHolesAndStrayGeometryAreRefused) {
  const auto origin = do_extract(*dir_ / "f.osgt");
  struct Case {
    std::string what, expect;
    std::function<void(osg::Geode&, osg::Geometry&)> change;
  };
  const std::vector<Case> cases = {
      {"a vertex dragged 25 m across its neighbours", "is not a TIN",
       [](osg::Geode&, osg::Geometry& g) {
         auto* v = static_cast<osg::Vec3Array*>(g.getVertexArray());
         osg::Vec3 lo = (*v)[0], hi = (*v)[0];
         for (const osg::Vec3& p : *v)
           for (int k = 0; k < 2; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
         const osg::Vec3 mid = (lo + hi) * 0.5f;
         size_t best = 0;
         for (size_t i = 0; i < v->size(); ++i)
           if (((*v)[i] - mid).length2() < ((*v)[best] - mid).length2()) best = i;
         (*v)[best].x() += 25.0f;
         v->dirty();
       }},
      {"triangles deleted in the middle of a tile", "has a hole",
       [](osg::Geode&, osg::Geometry& g) {
         auto* v = static_cast<osg::Vec3Array*>(g.getVertexArray());
         auto* idx = static_cast<osg::DrawElementsUInt*>(g.getPrimitiveSet(0));
         osg::Vec3 c;
         for (const osg::Vec3& p : *v) c += p;
         c /= float(v->size());
         osg::ref_ptr<osg::DrawElementsUInt> kept = new osg::DrawElementsUInt(GL_TRIANGLES);
         for (size_t t = 0; t + 2 < idx->size(); t += 3) {
           const osg::Vec3 m = ((*v)[(*idx)[t]] + (*v)[(*idx)[t + 1]] + (*v)[(*idx)[t + 2]]) / 3;
           if (std::hypot(m.x() - c.x(), m.y() - c.y()) > 10)
             kept->insert(kept->end(), idx->begin() + long(t), idx->begin() + long(t) + 3);
         }
         g.setPrimitiveSet(0, kept.get());
       }},
      {"a new piece 5 km away in a tile's group", "stands over",
       [](osg::Geode& geode, osg::Geometry& g) {
         const osg::Vec3 at =
             (*static_cast<osg::Vec3Array*>(g.getVertexArray()))[0] + osg::Vec3(-5000, 0, 0);
         osg::ref_ptr<osg::Geometry> box = new osg::Geometry;
         osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
         for (const osg::Vec3& d :
              {osg::Vec3(0, 0, 0), osg::Vec3(4, 0, 0), osg::Vec3(0, 4, 0), osg::Vec3(0, 0, 4)})
           v->push_back(at + d);
         box->setVertexArray(v.get());
         const GLuint f[] = {0, 2, 1, 0, 1, 3, 1, 2, 3, 2, 0, 3};
         box->addPrimitiveSet(new osg::DrawElementsUInt(GL_TRIANGLES, 12, f));
         geode.addDrawable(box.get());
       }},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    osg::ref_ptr<osg::Node> n = osgDB::readRefNodeFile((*dir_ / "f.osgt").string());
    ASSERT_TRUE(n);
    osg::Geode* geode = n->asGroup()->getChild(1)->asGroup()->getChild(0)->asGeode();
    cases[i].change(*geode, *geode->getDrawable(0)->asGeometry());
    const std::string name = "f" + std::to_string(i) + ".osgt";
    ASSERT_TRUE(osgDB::writeNodeFile(*n, (*dir_ / name).string(),
                                     new osgDB::Options("WriteImageHint=IncludeData")));
    Diagnostics d;
    auto p = plan(name, origin, d);
    ASSERT_TRUE(p) << d.render();
    BuildOptions o;
    o.out = *dir_ / ("refused-" + std::to_string(i));
    auto r = build(*p, o);
    ASSERT_FALSE(r.ok()) << cases[i].what;
    EXPECT_NE(r.status().message().find(cases[i].expect), std::string::npos)
        << cases[i].what << ": " << r.status().message();
    EXPECT_NE(r.status().message().find("map_15_"), std::string::npos) << r.status().message();
    EXPECT_FALSE(fs::exists(o.out)) << cases[i].what;
  }
}

TEST_F(Sculpt, ExporterDamageIsRepaired) {
  // What an OpenFlight -> .ive round trip does (thesis 3.4): extra Group levels, one Geode per
  // Geometry, a tile's mesh split into several Geometries.
  const auto origin = do_extract(*dir_ / "d.osgt");
  test::sculpt(*dir_ / "d.osgt", *dir_ / "d1.osgt", 30, 30, 20, 3);
  osg::ref_ptr<osg::Node> n = osgDB::readRefNodeFile((*dir_ / "d1.osgt").string());
  osg::ref_ptr<osg::Group> damaged = new osg::Group;
  damaged->setDescriptions(n->getDescriptions());
  for (unsigned c = 0; c < n->asGroup()->getNumChildren(); ++c) {
    osg::Group* tile = n->asGroup()->getChild(c)->asGroup();
    osg::Geometry* g = tile->getChild(0)->asGeode()->getDrawable(0)->asGeometry();
    osg::ref_ptr<osg::Group> extra = new osg::Group;
    extra->setName(tile->getName());
    osg::ref_ptr<osg::Group> inner = new osg::Group;  // an unnamed level in between
    extra->addChild(inner.get());
    const auto* idx = static_cast<const osg::DrawElementsUInt*>(g->getPrimitiveSet(0));
    const size_t half = (idx->size() / 6) * 3;
    for (int part = 0; part < 2; ++part) {
      osg::ref_ptr<osg::Geometry> piece = new osg::Geometry(*g, osg::CopyOp::SHALLOW_COPY);
      piece->setName("");
      piece->removePrimitiveSet(0, piece->getNumPrimitiveSets());
      piece->addPrimitiveSet(
          new osg::DrawElementsUInt(GL_TRIANGLES, idx->begin() + long(part ? half : 0),
                                    part ? idx->end() : idx->begin() + long(half)));
      osg::ref_ptr<osg::Geode> geode = new osg::Geode;
      geode->addDrawable(piece.get());
      inner->addChild(geode.get());
    }
    damaged->addChild(extra.get());
  }
  ASSERT_TRUE(osgDB::writeNodeFile(*damaged, (*dir_ / "damaged.osgt").string(),
                                   new osgDB::Options("WriteImageHint=IncludeData")));
  Diagnostics d;
  auto p = plan("damaged.osgt", origin, d);
  ASSERT_TRUE(p) << d.render();
  BuildOptions o;
  o.out = *dir_ / "repaired";
  ASSERT_TRUE(build(*p, o).ok());
  auto rep =
      inspect(o.out, true);  // one transform per tile, named, one Geode, right file, no cracks
  ASSERT_TRUE(rep.ok());
  EXPECT_TRUE(rep->problems.empty()) << rep->problems[0].file << " " << rep->problems[0].message;
  for (const PlanFile& f : p->files) {
    auto node = read_node(o.out / f.path);
    for (auto& [name, t] : find_transforms(node->get())) {
      ASSERT_EQ(t->getNumChildren(), 1u) << name;
      EXPECT_EQ(t->getChild(0)->asGeode()->getNumDrawables(), 1u) << name;
    }
  }
}

TEST_F(Sculpt, UnknownAndMissingGroupsAreErrors) {
  const auto origin = do_extract(*dir_ / "g.osgt");
  osg::ref_ptr<osg::Node> n = osgDB::readRefNodeFile((*dir_ / "g.osgt").string());
  n->asGroup()->getChild(0)->setName("map_15_1_1");  // renamed: unknown, and its tile missing
  ASSERT_TRUE(osgDB::writeNodeFile(*n, (*dir_ / "g2.osgt").string()));
  Diagnostics d;
  EXPECT_FALSE(plan("g2.osgt", origin, d));
  const std::string r = d.render();
  EXPECT_NE(r.find("group 'map_15_1_1' names map_15_1_1, a tile the dataset does not have"),
            std::string::npos)
      << r;
}

}  // namespace
}  // namespace r3dm

namespace r3dm {
namespace {

// A building modelled on top of the TIN (a separate closed box) is not terrain: it becomes a
// model piece at the finest level and simplified copies on coarser ones; the TIN stays.
TEST(SculptNewGeometry, ModelledBuildingBecomesAModel) {
  const fs::path dir = test::temp_dir("sculpt_new");
  ASSERT_TRUE(synth(test::small_options(dir / "src")).ok());
  auto ds = Dataset::open(dir / "src");
  const TileKey k{15, 8389, 101173};
  auto r = extract(*ds, {k}, dir / "one.osgt");
  ASSERT_TRUE(r.ok());
  osg::ref_ptr<osg::Node> n = osgDB::readRefNodeFile((dir / "one.osgt").string());
  osg::Geode* geode = n->asGroup()->getChild(0)->asGroup()->getChild(0)->asGeode();
  // A 12 m x 12 m x 30 m box, half over the west neighbour (not extracted): it stays with this tile
  // (file coordinates: the origin is the tile's south-west corner).
  osg::ref_ptr<osg::Geometry> box = new osg::Geometry;
  auto* v = new osg::Vec3Array;
  const float x0 = -8, y0 = 20, x1 = 4, y1 = 32, z0 = 60, z1 = 90;
  const float c[8][3] = {{x0, y0, z0}, {x1, y0, z0}, {x1, y1, z0}, {x0, y1, z0},
                         {x0, y0, z1}, {x1, y0, z1}, {x1, y1, z1}, {x0, y1, z1}};
  for (const auto& p : c) v->push_back(osg::Vec3(p[0], p[1], p[2]));
  box->setVertexArray(v);
  const unsigned q[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                            {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
  auto* idx = new osg::DrawElementsUInt(GL_TRIANGLES);
  for (const auto& f : q)
    for (unsigned i : {f[0], f[1], f[2], f[0], f[2], f[3]}) idx->push_back(i);
  box->addPrimitiveSet(idx);
  geode->addDrawable(box.get());
  ASSERT_TRUE(osgDB::writeNodeFile(*n, (dir / "built.osgt").string(),
                                   new osgDB::Options("WriteImageHint=IncludeData")));
  Diagnostics d;
  auto p = test::plan_manifest(dir / "p.toml",
                               "schema_version = 1\ncrs = \"EPSG:3006+5613\"\n\n[[edit]]\nid = "
                               "\"hall\"\nkind = \"patch\"\nsource = \"built.osgt\"\n",
                               dir / "src", d);
  ASSERT_TRUE(p) << d.render();
  BuildOptions o;
  o.out = dir / "out";
  ASSERT_TRUE(build(*p, o).ok());
  auto rep = inspect(o.out, true);
  ASSERT_TRUE(rep.ok());
  EXPECT_TRUE(rep->problems.empty()) << rep->problems[0].file << " " << rep->problems[0].message;
  std::map<int, size_t> tris;
  for (int L = 13; L <= 15; ++L) {
    const TileKey t = k.ancestor(L);
    auto node = read_node(o.out / ds->info.file_path(ds->info.file_key(t)));
    osg::MatrixTransform* mt = find_transforms(node->get()).at(t.name());
    osg::Geode* g = mt->getChild(0)->asGeode();
    for (unsigned i = 0; i < g->getNumDrawables(); ++i)
      if (g->getDrawable(i)->getName() == "r3dm-edit:hall")
        tris[L] += g->getDrawable(i)->asGeometry()->getPrimitiveSet(0)->getNumIndices() / 3;
    if (L == 15) {
      // The terrain of the tile is what it was.
      auto before = read_node(dir / "src" / ds->info.file_path(ds->info.file_key(t)));
      EXPECT_EQ(read_tile_mesh(*mt)->xyz,
                read_tile_mesh(*find_transforms(before->get()).at(t.name()))->xyz);
    }
  }
  EXPECT_EQ(tris[15], 12u);
  EXPECT_GT(tris[14], 0u);
  EXPECT_LE(tris[14], tris[15]);
}

}  // namespace
}  // namespace r3dm

namespace r3dm {
namespace {

TEST(SculptReal, IgnLidarRoundTripAndSculpt) {
  const std::string dem = test::shared_data("ign_lidarhd/ign_lidarhd_dsm_0.5m.tif");
  if (dem.empty()) GTEST_SKIP() << "../shared/data not present";
  const fs::path dir = test::temp_dir("sculpt_ign");
  SynthOptions so;
  so.out = dir / "src";
  so.dem = dem;
  so.texture_size = 32;
  so.jobs = 2;
  ASSERT_TRUE(synth(so).ok());
  auto ds = Dataset::open(so.out);
  const double cx = 0.5 * (ds->info.extent.min[0] + ds->info.extent.max[0]),
               cy = 0.5 * (ds->info.extent.min[1] + ds->info.extent.max[1]);
  Diagnostics d;
  std::vector<PlanPolygon> area;
  ASSERT_TRUE(selection_area({cx - 60, cy - 60, cx + 60, cy + 60}, "", "", ds->info, area, d))
      << d.render();
  std::vector<TileKey> leaves;
  for (const TileChain& c : select_tiles(*ds, area)) leaves.push_back(c.leaf);
  ASSERT_EQ(leaves.size(), 4u);
  auto ex = extract(*ds, leaves, dir / "ign.flt");
  ASSERT_TRUE(ex.ok()) << ex.status().message();
  auto run = [&](const std::string& file, const fs::path& out) {
    std::ostringstream f;
    f.precision(17);
    f << "schema_version = 1\ncrs = \"EPSG:2154\"\n\n[[edit]]\nid = \"s\"\nkind = "
         "\"patch\"\nsource = \""
      << file << "\"\norigin = [" << ex->origin[0] << ", " << ex->origin[1] << ", " << ex->origin[2]
      << "]\n";
    Diagnostics dd;
    auto p = test::plan_manifest(dir / "p.toml", f.str(), so.out, dd);
    ASSERT_TRUE(p) << dd.render();
    BuildOptions o;
    o.out = out;
    auto r = build(*p, o);
    EXPECT_TRUE(r.ok()) << r.status().message();
  };
  // The identity round trip on real data, through every extract format (.osgt once failed
  // here: it was written with 6 significant digits).
  for (const std::string ext : {".flt", ".osgt", ".osgb", ".obj"}) {
    if (ext != ".flt") {
      ASSERT_TRUE(extract(*ds, leaves, dir / ("ign" + ext)).ok()) << ext;
    }
    run("ign" + ext, dir / ("same" + ext));
    auto a = test::read_tree(so.out), b = test::read_tree(dir / ("same" + ext));
    b.erase("r3dm-edit.lock");
    b.erase("r3dm-edit.explain.json");
    for (const auto& [path, bytes] : a)
      EXPECT_TRUE(b.count(path) && b[path] == bytes) << ext << ": " << path << " differs";
    for (const auto& [path, bytes] : b)
      EXPECT_TRUE(a.count(path)) << ext << ": " << path << " is new";
  }
  test::sculpt(dir / "ign.flt", dir / "bowl.flt", 0, 0, 50, 3);
  run("bowl.flt", dir / "bowl");
  auto rep = inspect(dir / "bowl", true);
  ASSERT_TRUE(rep.ok());
  EXPECT_TRUE(rep->problems.empty()) << rep->problems[0].file << " " << rep->problems[0].message;
  // Every coarser level follows the sculpt within its bound (sculpt_levels_test.cc).
  for (const test::LevelMiss& m :
       test::coarse_misses(so.out, dir / "bowl", {cx - 60, cy - 60, cx + 60, cy + 60}))
    EXPECT_EQ(m.over, 0u) << "level " << m.level << ": " << m.over << " of " << m.points
                          << " points over " << m.bound << " m, the worst " << m.worst << " m at "
                          << m.worst_at;
}

// A tile group left without geometry is not a patched tile: the plan, not the build, says the
// extract lost it (resolving and building assign geometry to tiles by one rule).
TEST_F(Sculpt, AGroupWithoutGeometryIsMissingAtPlanTime) {
  const auto origin = do_extract(*dir_ / "e.osgt");
  osg::ref_ptr<osg::Node> n = osgDB::readRefNodeFile((*dir_ / "e.osgt").string());
  struct Strip : osg::NodeVisitor {
    Strip() : osg::NodeVisitor(TRAVERSE_ALL_CHILDREN) {}
    void apply(osg::Geode& g) override {
      if (!done) g.removeDrawables(0, g.getNumDrawables()), done = true;
    }
    bool done = false;
  } strip;
  n->accept(strip);
  ASSERT_TRUE(strip.done);
  ASSERT_TRUE(osgDB::writeNodeFile(*n, (*dir_ / "e2.osgt").string()));
  Diagnostics d;
  EXPECT_FALSE(plan("e2.osgt", origin, d));
  EXPECT_NE(d.render().find("of the extract is missing from e2.osgt"), std::string::npos)
      << d.render();
}

}  // namespace
}  // namespace r3dm
