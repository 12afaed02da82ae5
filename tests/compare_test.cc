// compare A B: two builds that differ by one edit's dz differ exactly on that edit's tiles, by
// that much at the finest level; a dataset equals itself.
#include "runtime/compare.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "runtime/executor.h"
#include "runtime/synth/synth.h"
#include "tests/test_util.h"

namespace r3dm {
namespace {

namespace fs = std::filesystem;
const std::string kCli = R3DM_CLI;

std::string with_dz(const std::string& dz) {
  std::string m = std::string(test::kPadManifest) + test::kDykeEdit;
  m.replace(m.find("dz = 2.5"), 8, "dz = " + dz);
  return m;
}

TEST(Compare, TwoBuildsDifferOnTheChangedEditsTilesByItsDz) {
  const fs::path dir = test::temp_dir("compare");
  ASSERT_TRUE(synth(test::small_options(dir / "src")).ok());
  Plan plans[2];
  for (int i = 0; i < 2; ++i) {
    Diagnostics d;
    auto p = test::plan_manifest(dir / ("m" + std::to_string(i) + ".toml"),
                                 with_dz(i ? "3.5" : "2.5"), dir / "src", d);
    ASSERT_TRUE(p) << d.render();
    plans[i] = *p;
    BuildOptions o;
    o.out = dir / ("out" + std::to_string(i));
    ASSERT_TRUE(build(*p, o).ok());
  }
  auto same = compare_datasets(dir / "out0", dir / "out0");
  ASSERT_TRUE(same.ok());
  EXPECT_TRUE(same->same());
  auto c = compare_datasets(dir / "out0", dir / "out1");
  ASSERT_TRUE(c.ok()) << c.status().message();
  EXPECT_FALSE(c->same());
  const int leaf = plans[1].info.grid.leaf_level;
  const PlanEdit& dyke = plans[1].edits[1];
  ASSERT_EQ(dyke.id, "dyke");
  for (const LevelComparison& l : c->levels) {
    if (l.level < 0) continue;
    std::set<TileKey> expected(
        dyke.tiles_per_level[size_t(l.level - plans[1].info.root_level)].begin(),
        dyke.tiles_per_level[size_t(l.level - plans[1].info.root_level)].end());
    std::set<TileKey> got;
    for (const TileDifference& t : l.tiles) got.insert(t.key);
    EXPECT_EQ(got, expected) << "level " << l.level;  // the pad's tiles are the same bytes
    if (l.level == leaf) {
      EXPECT_NEAR(l.max_abs_dz, 1.0, 1e-3);
    }
  }
  std::string out;
  EXPECT_EQ(test::run(kCli + " compare '" + (dir / "out0").string() + "' '" +
                          (dir / "out1").string() + "' --json --exit-code",
                      &out),
            1);
  EXPECT_NE(out.find("\"same\": false"), std::string::npos) << out;
  EXPECT_EQ(test::run(kCli + " compare '" + (dir / "out0").string() + "' '" +
                          (dir / "out0").string() + "' --exit-code",
                      &out),
            0)
      << out;
  EXPECT_NE(out.find("the datasets are identical"), std::string::npos) << out;
  EXPECT_EQ(test::run(kCli + " compare '" + (dir / "nowhere").string() + "' '" +
                          (dir / "out0").string() + "'",
                      &out),
            3)
      << out;
}

}  // namespace
}  // namespace r3dm
