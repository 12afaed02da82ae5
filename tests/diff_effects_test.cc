// r3dm-edit diff --dataset: the effect of each changed edit, from both versions planned and only
// their finest tiles computed in memory (runtime/exec/preview.h); nothing is written.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "runtime/exec/preview.h"
#include "runtime/exec/tile_work.h"
#include "runtime/executor.h"
#include "runtime/synth/synth.h"
#include "runtime/tile_io.h"
#include "tests/test_util.h"

namespace r3dm {
namespace {

namespace fs = std::filesystem;
const std::string kCli = R3DM_CLI;

class DiffEffects : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(test::temp_dir("diff-effects"));
    ASSERT_TRUE(synth(test::small_options(*dir_ / "src")).ok());
  }
  static void TearDownTestSuite() { delete dir_; }
  static Plan plan(const std::string& name, const std::string& text) {
    Diagnostics d;
    auto p = test::plan_manifest(*dir_ / name, text, *dir_ / "src", d);
    EXPECT_TRUE(p) << d.render();
    return p ? *p : Plan{};
  }
  static fs::path* dir_;
};
fs::path* DiffEffects::dir_ = nullptr;

// A finest tile of a built dataset, as the executor reads it.
WorldMesh built_leaf(const fs::path& out, const DatasetInfo& info, const TileKey& k) {
  auto n = read_node(out / info.file_path(info.file_key(k)));
  EXPECT_TRUE(n.ok());
  if (!n.ok()) return {};
  auto ts = find_transforms(n->get());
  auto m = read_tile_mesh(*ts.at(k.name()));
  EXPECT_TRUE(m.ok());
  return m.ok() ? exec::load_work(*m).mesh : WorldMesh{};
}

std::string with_dz(double dz) {
  std::string m = std::string(test::kPadManifest) + test::kDykeEdit;
  m.replace(m.find("dz = 2.5"), 8, "dz = " + std::to_string(dz));
  return m;
}

TEST_F(DiffEffects, OffsetChangeFillsItsFootprintByTheDifference) {
  const Plan a = plan("a.toml", with_dz(2.5)), b = plan("b.toml", with_dz(3.5));
  const std::string before = test::sha_tree(*dir_ / "src");
  exec::Preview preview;
  auto effects = exec::edit_effects(a, b, {"dyke"}, &preview);
  ASSERT_TRUE(effects.ok()) << effects.status().message();
  const EditEffect& e = effects->at("dyke");
  ASSERT_EQ(e.parameters.size(), 1u);
  EXPECT_EQ(e.parameters[0].key, "dz");
  EXPECT_EQ(e.parameters[0].old_value, "2.5000");
  EXPECT_EQ(e.parameters[0].new_value, "3.5000");
  const GroundEffect& g = e.ground;
  ASSERT_TRUE(g.measured);
  EXPECT_NEAR(g.max_abs_dz, 1.0, 1e-6);
  EXPECT_EQ(g.cut, 0.0);
  EXPECT_GT(g.fill, 1400.0 * 0.5);  // 70 m x 20 m, 1 m more (less the ramps of its edge TIN)
  EXPECT_LE(g.fill, 1400.0 * 1.0 + 1e-6 + 200 * 1.0);
  EXPECT_EQ(test::sha_tree(*dir_ / "src"), before);  // only read
  // Exactly what the two builds make on those tiles.
  for (const auto& [name, p] : {std::pair{"out-a", &a}, {"out-b", &b}}) {
    BuildOptions o;
    o.out = *dir_ / name;
    ASSERT_TRUE(build(*p, o).ok());
  }
  std::map<TileKey, WorldMesh> built_a, built_b;
  for (const auto& [k, m] : preview.after.tiles) {
    built_a[k] = built_leaf(*dir_ / "out-a", a.info, k);
    built_b[k] = built_leaf(*dir_ / "out-b", b.info, k);
    EXPECT_EQ(built_b[k].z.size(), m.z.size()) << k.name();
  }
  const GroundEffect built =
      exec::measure_ground(built_a, built_b, b.info.grid, exec::sample_step(b.info));
  EXPECT_NEAR(built.fill, g.fill, 1e-3);  // tiles are stored in float: equal to float precision
  EXPECT_NEAR(built.area_changed, g.area_changed, 1e-9);
  EXPECT_NEAR(built.max_abs_dz, g.max_abs_dz, 1e-4);
  // The unchanged pad: nothing measured where it is.
  auto pad = exec::edit_effects(a, b, {"pad"});
  ASSERT_TRUE(pad.ok());
  EXPECT_TRUE(pad->at("pad").parameters.empty());
  EXPECT_EQ(pad->at("pad").ground.area_changed, 0.0);
}

}  // namespace
}  // namespace r3dm
