#include "runtime/kernels/boundary_insert.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace r3dm {
namespace {

TEST(BoundaryInsert, BlendCurveStaysOutsideAtConvexCorners) {
  const std::vector<std::vector<std::array<double, 2>>> ring = {
      {{0, 0}, {10, 0}, {10, 10}, {0, 10}}};
  const auto segs = boundary_segments(ring, 2.0);
  ASSERT_GT(segs.size(), 8u);
  // Distance from p to the square.
  auto away = [](const std::array<double, 2>& p) {
    const double dx = std::max({0.0 - p[0], 0.0, p[0] - 10}),
                 dy = std::max({0.0 - p[1], 0.0, p[1] - 10});
    return std::hypot(dx, dy);
  };
  for (size_t i = 4; i < segs.size(); ++i)
    for (int k = 0; k <= 20; ++k) {
      // No point of the band's edge is closer than the blend (the band lies within the curve),
      // and none is further out than its corner arcs' chords need (0.3 rad steps).
      const double t = k / 20.0;
      const std::array<double, 2> p{segs[i][0][0] + t * (segs[i][1][0] - segs[i][0][0]),
                                    segs[i][0][1] + t * (segs[i][1][1] - segs[i][0][1])};
      EXPECT_GE(away(p), 2.0 - 1e-9) << p[0] << "," << p[1];
      EXPECT_LE(away(p), 2.0 / std::cos(0.15) + 1e-9) << p[0] << "," << p[1];
    }
  // Without blend, a wall: the second ring lies kWallWidth out.
  const auto wall = boundary_segments(ring, 0.0);
  ASSERT_GT(wall.size(), 8u);
  for (size_t i = 4; i < wall.size(); ++i) EXPECT_NEAR(away(wall[i][0]), kWallWidth, 1e-4);
  EXPECT_EQ(boundary_segments(ring, -1).size(), 4u) << "the rings alone";
}

}  // namespace
}  // namespace r3dm
