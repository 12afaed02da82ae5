// clear_footprint follows the model's real outline, not its box, and the cleared ground meets
// the model's base.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>

#include "compiler/region.h"
#include "runtime/exec/tile_work.h"
#include "runtime/executor.h"
#include "runtime/kernels/tin_locator.h"
#include "runtime/synth/synth.h"
#include "runtime/tile_io.h"
#include "tests/test_util.h"

namespace r3dm {
namespace {

namespace fs = std::filesystem;

// An L of two 10 m high boxes in model coordinates: x 0..20 by y 0..6, and x 0..6 by y 6..20,
// from z = z0 up.
void write_l_model(const fs::path& file, double z0 = 0) {
  std::ofstream o(file);
  int base = 0;
  auto box = [&](double x0, double y0, double x1, double y1) {
    for (int c = 0; c < 8; ++c)
      o << "v " << (c & 1 ? x1 : x0) << " " << (c & 2 ? y1 : y0) << " " << (c & 4 ? z0 + 10 : z0)
        << "\n";
    const int f[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                          {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
    for (const auto& t : f)
      o << "f " << base + t[0] + 1 << " " << base + t[1] + 1 << " " << base + t[2] + 1 << "\n";
    base += 8;
  };
  box(0, 0, 20, 6);
  box(0, 6, 6, 20);
}

struct Terrain {
  std::vector<std::array<double, 3>> before, after;  // original vertices, world coordinates
};

// The finest level's original vertices of every rewritten file, in the source and in OUT.
// The source's finest vertices, and the built surface's height at each of them (the build
// leaves out vertices thinning removed, so the surface is sampled, not its vertices).
Terrain finest_terrain(const Plan& p, const fs::path& src, const fs::path& out) {
  Terrain t;
  for (const PlanFile& f : p.files) {
    auto a = read_node(src / f.path), b = read_node(out / f.path);
    for (auto& [name, tr] : find_transforms(a->get())) {
      if (TileKey::parse(name)->level != p.info.grid.leaf_level) continue;
      auto ma = read_tile_mesh(*tr), mb = read_tile_mesh(*find_transforms(b->get()).at(name));
      const MeshSurface after(exec::load_work(*mb).mesh);
      for (size_t v = 0; v < ma->vertex_count(); ++v) {
        const double x = ma->anchor[0] + ma->xyz[3 * v], y = ma->anchor[1] + ma->xyz[3 * v + 1];
        const auto z = after.height(x, y);
        if (!z) continue;
        t.before.push_back({x, y, ma->anchor[2] + ma->xyz[3 * v + 2]});
        t.after.push_back({x, y, double(float(*z))});  // (as a stored vertex would read)
      }
    }
  }
  return t;
}

class ClearFootprint : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(test::temp_dir("clear"));
    ASSERT_TRUE(synth(test::small_options(*dir_ / "src")).ok());
    write_l_model(*dir_ / "l.obj");
    write_l_model(*dir_ / "l_raised.obj", 2.0);  // its origin 2 m below its base
  }
  static void TearDownTestSuite() { delete dir_; }
  // The L model placed by `keys` (after its source), planned into `p` and built into
  // dir/<name>; the output folder.
  static fs::path build_l(const std::string& name, const std::string& keys,
                          std::optional<Plan>& p) {
    Diagnostics d;
    p = test::plan_manifest(*dir_ / (name + ".toml"),
                            "schema_version = 1\ncrs = \"EPSG:3006+5613\"\n\n[[edit]]\nid = "
                            "\"l\"\nkind = \"model\"\nsource = \"l.obj\"\n" +
                                keys,
                            *dir_ / "src", d);
    EXPECT_TRUE(p) << d.render();
    BuildOptions o;
    o.out = *dir_ / name;
    if (p) {
      EXPECT_TRUE(build(*p, o).ok());
    }
    return o.out;
  }
  static fs::path* dir_;
};
fs::path* ClearFootprint::dir_ = nullptr;

constexpr double kX = 536960, kY = 6475136, kHeading = 30, kMargin = 0.5, kScale = 3;

TEST_F(ClearFootprint, FollowsTheModelsOutlineAndClearsToItsBase) {
  std::optional<Plan> p;
  const fs::path out = build_l("out",
                               "position = [536960.0, 6475136.0, 50.0]\nheading = 30.0\nscale = "
                               "3.0\n[edit.clear_footprint]\nmargin = 0.5\n",
                               p);
  ASSERT_TRUE(p);
  const Terrain t = finest_terrain(*p, *dir_ / "src", out);
  ASSERT_EQ(t.before.size(), t.after.size());
  size_t inside = 0, notch = 0;
  for (size_t i = 0; i < t.before.size(); ++i) {
    // Back into the model's frame (+x of the model points along the heading).
    const double dx = t.before[i][0] - kX, dy = t.before[i][1] - kY;
    const double a = (90.0 - kHeading) * M_PI / 180;
    const double u = (dx * std::cos(a) + dy * std::sin(a)) / kScale,
                 v = (-dx * std::sin(a) + dy * std::cos(a)) / kScale;
    const bool in_l = (u > 0 && u < 20 && v > 0 && v < 6) || (u > 0 && u < 6 && v > 0 && v < 20);
    if (in_l) {
      ++inside;
      EXPECT_NEAR(t.after[i][2], 50.0, 1e-3) << "cleared to the model's base (z = 50)";
    }
    // In the L's box but clear of the L by more than the margin: the notch keeps its ground.
    const double clear = (kMargin + 0.05) / kScale;
    if (u > 6 + clear && u < 20 && v > 6 + clear && v < 20) {
      ++notch;
      EXPECT_EQ(t.after[i][2], t.before[i][2]) << u << " " << v;
    }
  }
  EXPECT_GE(inside, 5u);
  EXPECT_GE(notch, 5u) << "the test must look at the notch";
}

TEST_F(ClearFootprint, WithZFromTerrainTheBaseSitsOnTheClearedGround) {
  Diagnostics d;
  const std::string m =
      "schema_version = 1\ncrs = \"EPSG:3006+5613\"\n\n[[edit]]\nid = \"l\"\nkind = "
      "\"model\"\nsource = \"l_raised.obj\"\nposition = [536960.0, 6475136.0, \"terrain\"]\n"
      "z_offset = 0.25\nclear_footprint = true\n";
  auto p = test::plan_manifest(*dir_ / "m.toml", m, *dir_ / "src", d);
  ASSERT_TRUE(p) << d.render();
  ASSERT_EQ(p->edits.size(), 2u);
  const FlattenOp& clear = std::get<FlattenOp>(p->edits[0].op);
  const ModelOp& model = std::get<ModelOp>(p->edits[1].op);
  EXPECT_EQ(clear.rule, HeightRule::kMin);
  // The base, not the origin (2 m below it), is set z_offset above the cleared ground.
  EXPECT_NEAR(model.position[2] + 2.0, clear.c + 0.25, 1e-9);
}

// Every coarse level meets the model's seat along its base outline, though the step of a
// clear_footprint without blend (here a plinth 25 m above the ground, a 60 x 60 m L) lies within
// one sample: the model neither floats over nor sinks into the level a viewer sees from afar
// (the levels had the base corners up to 29 m above their ground).
TEST_F(ClearFootprint, EveryLevelMeetsTheModelsBase) {
  const double base = 95.0;
  std::optional<Plan> p;
  const fs::path out = build_l("seat",
                               "position = [536950.0, 6475120.0, 95.0]\nheading = 30.0\nscale = "
                               "3.0\nclear_footprint = true\n",
                               p);
  ASSERT_TRUE(p);
  // The L's base corners, in the world: where the model's walls stand on the ground.
  const double a = (90.0 - 30.0) * M_PI / 180;
  std::vector<std::array<double, 2>> corners;
  for (const auto& c : std::vector<std::array<double, 2>>{
           {0, 0}, {20, 0}, {20, 6}, {6, 6}, {6, 20}, {0, 20}, {10, 0}, {0, 10}, {13, 6}})
    corners.push_back({536950.0 + kScale * (c[0] * std::cos(a) - c[1] * std::sin(a)),
                       6475120.0 + kScale * (c[0] * std::sin(a) + c[1] * std::cos(a))});
  for (int level = p->info.root_level; level < p->info.grid.leaf_level; ++level) {
    const double bound = p->info.tin_error * p->info.sample_spacing(level);
    std::vector<std::unique_ptr<WorldMesh>> keep;
    std::map<TileKey, std::unique_ptr<MeshSurface>> surface;
    for (const auto& [k, mesh] : test::level_meshes(out, level)) {
      keep.push_back(std::make_unique<WorldMesh>(exec::load_work(mesh).mesh));
      surface[k] = std::make_unique<MeshSurface>(*keep.back());
    }
    for (const auto& c : corners) {
      auto it = surface.find(p->info.grid.key_at(level, c[0], c[1]));
      ASSERT_NE(it, surface.end());
      const auto z = it->second->height(c[0], c[1]);
      ASSERT_TRUE(z);
      EXPECT_NEAR(*z, base, bound) << "level " << level << " at " << c[0] << ", " << c[1];
    }
  }
}

}  // namespace
}  // namespace r3dm
