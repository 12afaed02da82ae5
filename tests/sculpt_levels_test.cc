// A sculpt's coarser levels: each follows the finest level's change within its own error bound
// (tin_error x its sample spacing), as flattens and offsets do (runtime/exec/coarse_tile.cc),
// so the sculpt does not pop in or out as the viewer pages between levels.
#include <gtest/gtest.h>

#include <sstream>

#include "compiler/select.h"
#include "runtime/dataset.h"
#include "runtime/executor.h"
#include "runtime/extract.h"
#include "runtime/inspect.h"
#include "tests/sculpt_tool.h"
#include "tests/test_util.h"

namespace r3dm {
namespace {

namespace fs = std::filesystem;

TEST(SculptLevels, EachCoarseLevelFollowsTheSculptWithinItsBound) {
  const fs::path dir = test::temp_dir("sculpt-levels");
  ASSERT_TRUE(synth(test::small_options(dir / "src")).ok());
  auto ds = Dataset::open(dir / "src");
  ASSERT_TRUE(ds.ok());
  Diagnostics d;
  std::vector<PlanPolygon> area;
  ASSERT_TRUE(selection_area({536900, 6475100, 537020, 6475170}, "", "", ds->info, area, d))
      << d.render();
  std::vector<TileKey> leaves;
  std::array<double, 4> region{1e300, 1e300, -1e300, -1e300};
  const TileGrid& g = ds->info.grid;
  for (const TileChain& c : select_tiles(*ds, area)) {
    leaves.push_back(c.leaf);
    region = {std::min(region[0], g.min_x(c.leaf)), std::min(region[1], g.min_y(c.leaf)),
              std::max(region[2], g.max_x(c.leaf)), std::max(region[3], g.max_y(c.leaf))};
  }
  ASSERT_EQ(leaves.size(), 4u);
  auto ex = extract(*ds, leaves, dir / "base.osgt");
  ASSERT_TRUE(ex.ok()) << ex.status().message();
  // A wide bowl across the corner the four tiles share and a narrow deep pit: curved ground
  // that a coarse level's long triangles, moved at their corners only, would cut through.
  test::sculpt(dir / "base.osgt", dir / "bowl.osgt", 0, 0, 30, 8);
  test::sculpt(dir / "bowl.osgt", dir / "pits.osgt", 28, -30, 14, 5);
  std::ostringstream f;
  f.precision(17);
  f << "schema_version = 1\ncrs = \"EPSG:3006+5613\"\n\n[[edit]]\nid = \"s\"\nkind = \"patch\"\n"
    << "source = \"pits.osgt\"\norigin = [" << ex->origin[0] << ", " << ex->origin[1] << ", "
    << ex->origin[2] << "]\n";
  auto p = test::plan_manifest(dir / "p.toml", f.str(), dir / "src", d);
  ASSERT_TRUE(p) << d.render();
  BuildOptions o;
  o.out = dir / "out";
  auto r = build(*p, o);
  ASSERT_TRUE(r.ok()) << r.status().message();
  auto rep = inspect(o.out, true);
  ASSERT_TRUE(rep.ok());
  EXPECT_TRUE(rep->problems.empty()) << rep->problems[0].file << " " << rep->problems[0].message;
  const auto misses = test::coarse_misses(dir / "src", o.out, region);
  ASSERT_EQ(misses.size(), size_t(ds->info.grid.leaf_level - ds->info.root_level));
  for (const test::LevelMiss& m : misses) {
    EXPECT_GT(m.points, 50u) << "level " << m.level;
    EXPECT_EQ(m.over, 0u) << "level " << m.level << ": " << m.over << " of " << m.points
                          << " sample points miss the sculpt by more than " << m.bound
                          << " m, the worst by " << m.worst << " m at " << m.worst_at;
  }
}

}  // namespace
}  // namespace r3dm
