// A cut or fill flatten at the finest level: min (cut) or max (fill) of the ground and the
// target, everywhere inside the footprint, not only at the vertices (the line where the ground
// meets the target is in the TIN: runtime/kernels/target_contour.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "runtime/dataset.h"
#include "runtime/exec/tile_work.h"
#include "runtime/executor.h"
#include "runtime/inspect.h"
#include "runtime/kernels/tin_locator.h"
#include "runtime/synth/synth.h"
#include "tests/test_util.h"

namespace r3dm {
namespace {

namespace fs = std::filesystem;

test::LevelSurface finest(const fs::path& ds) { return test::level_surface(ds, 15); }

TEST(FlattenModes, CutAndFillAreExactInsideTheFootprint) {
  const fs::path dir = test::temp_dir("flatten-modes");
  ASSERT_TRUE(synth(test::small_options(dir / "src")).ok());
  const test::LevelSurface src = finest(dir / "src");
  // A 40 m square across a tile border, its target the mean ground under it: ground on both
  // sides of it.
  const double x0 = 536576.0 + 364, y0 = 6474752.0 + 364, side = 40;
  double sum = 0;
  int n = 0;
  for (double x = x0; x <= x0 + side; x += 1)
    for (double y = y0; y <= y0 + side; y += 1)
      if (auto z = src.at(x, y)) sum += *z, ++n;
  ASSERT_GT(n, 0);
  const double target = std::round(sum / n * 100) / 100;
  for (const char* mode : {"cut", "fill"}) {
    const std::string name = mode;
    char poly[256];
    std::snprintf(poly, sizeof poly, "[[%.1f, %.1f], [%.1f, %.1f], [%.1f, %.1f], [%.1f, %.1f]]", x0,
                  y0, x0 + side, y0, x0 + side, y0 + side, x0, y0 + side);
    Diagnostics d;
    auto p = test::plan_manifest(dir / (name + ".toml"),
                                 "schema_version = 1\ncrs = \"EPSG:3006+5613\"\n\n[[edit]]\nid = "
                                 "\"pad\"\nkind = \"flatten\"\nheight = " +
                                     std::to_string(target) + "\nmode = \"" + name +
                                     "\"\n\n[edit.footprint]\npolygon = " + poly + "\n",
                                 dir / "src", d);
    ASSERT_TRUE(p) << d.render();
    BuildOptions o;
    o.out = dir / ("out-" + name);
    ASSERT_TRUE(build(*p, o).ok());
    const test::LevelSurface out = finest(o.out);
    size_t looked = 0, crossed = 0;
    double worst = 0;
    for (double x = x0 + 0.05; x < x0 + side; x += 0.37)
      for (double y = y0 + 0.05; y < y0 + side; y += 0.37) {
        const auto a = src.at(x, y), b = out.at(x, y);
        if (!a || !b) continue;
        const double want = name == "cut" ? std::min(*a, target) : std::max(*a, target);
        worst = std::max(worst, std::fabs(*b - want));
        ++looked, crossed += (*a > target) != (name == "cut");
      }
    EXPECT_GT(looked, 10000u);
    EXPECT_GT(crossed, looked / 10) << "the target does not split the ground";
    EXPECT_LE(worst, 1e-3) << mode << ": the surface is not min/max(ground, target)";
    auto check = inspect(o.out, true);
    ASSERT_TRUE(check.ok());
    EXPECT_TRUE(check->problems.empty()) << check->problems.front().message;
  }
}

}  // namespace
}  // namespace r3dm
