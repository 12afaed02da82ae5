#include "runtime/kernels/boundary_insert.h"

#include <gtest/gtest.h>

#include <cmath>

namespace r3dm {
namespace {

WorldMesh square(double z) {
  WorldMesh m;
  m.add(0, 0, z, 0, 0);
  m.add(10, 0, z + 1, 1, 0);
  m.add(10, 10, z + 2, 1, 1);
  m.add(0, 10, z + 1, 0, 1);
  m.tri = {0, 1, 2, 0, 2, 3};
  return m;
}

double area(const WorldMesh& m) {
  double a = 0;
  for (size_t t = 0; t < m.tri.size(); t += 3) {
    const uint32_t i = m.tri[t], j = m.tri[t + 1], k = m.tri[t + 2];
    const double s = (m.x[j] - m.x[i]) * (m.y[k] - m.y[i]) - (m.y[j] - m.y[i]) * (m.x[k] - m.x[i]);
    EXPECT_GT(s, 0) << "every triangle stays counter-clockwise and non-degenerate";
    a += 0.5 * s;
  }
  return a;
}

TEST(BoundaryInsert, SplitsAlongTheSegmentAndKeepsTheSurface) {
  WorldMesh m = square(5);
  insert_segment(m, {2, 3}, {8, 6});
  EXPECT_NEAR(area(m), 100.0, 1e-9);
  EXPECT_GT(m.size(), 4u);
  // Every new vertex lies on the old plane pieces: z interpolates the original surface.
  for (size_t v = 4; v < m.size(); ++v) {
    const bool lower = m.y[v] <= m.x[v];  // triangle (0,1,2): z = 5 + x/10 + y/10
    const double expect = lower ? 5 + m.x[v] / 10 + m.y[v] / 10 : 5 + m.x[v] / 10 + m.y[v] / 10;
    EXPECT_NEAR(m.z[v], expect, 1e-9);
  }
  // The original vertices are untouched.
  EXPECT_EQ(m.x[2], 10.0);
  EXPECT_EQ(m.z[2], 7.0);
}

TEST(BoundaryInsert, SharedEdgeSplitsIdenticallyInNeighbours) {
  // Two tiles sharing the edge x = 10; a segment crossing it, inserted in each separately.
  WorldMesh a = square(0), b;
  b.add(10, 0, 1, 0, 0);
  b.add(20, 0, 0, 1, 0);
  b.add(20, 10, 3, 1, 1);
  b.add(10, 10, 2, 0, 1);
  b.tri = {0, 1, 2, 0, 2, 3};
  insert_segment(a, {5, 2}, {15, 7.3});
  insert_segment(b, {5, 2}, {15, 7.3});
  std::vector<std::array<double, 3>> ea, eb;
  for (size_t v = 0; v < a.size(); ++v)
    if (a.x[v] == 10) ea.push_back({a.x[v], a.y[v], a.z[v]});
  for (size_t v = 0; v < b.size(); ++v)
    if (b.x[v] == 10) eb.push_back({b.x[v], b.y[v], b.z[v]});
  std::sort(ea.begin(), ea.end());
  std::sort(eb.begin(), eb.end());
  EXPECT_EQ(ea, eb);  // bit-identical border vertices
  EXPECT_EQ(ea.size(), 3u);
}

TEST(BoundaryInsert, BlendCurveStaysOutsideAtConvexCorners) {
  const std::vector<std::vector<std::array<double, 2>>> ring = {
      {{0, 0}, {10, 0}, {10, 10}, {0, 10}}};
  const auto segs = boundary_segments(ring, 2.0);
  ASSERT_GT(segs.size(), 8u);
  for (size_t i = 4; i < segs.size(); ++i)
    for (const auto& p : segs[i]) {
      // Every point of the band's edge is 2 m from the square (outside it).
      const double dx = std::max({0.0 - p[0], 0.0, p[0] - 10}),
                   dy = std::max({0.0 - p[1], 0.0, p[1] - 10});
      EXPECT_NEAR(std::hypot(dx, dy), 2.0, 1e-9) << p[0] << "," << p[1];
    }
}

}  // namespace
}  // namespace r3dm

namespace r3dm {
namespace {

TEST(BoundaryInsert, SegmentEndOnAnExistingEdgeBecomesAVertex) {
  WorldMesh m = square(0);
  // (5, 5) lies on the diagonal 0-2 shared by both triangles.
  insert_segment(m, {5, 5}, {8, 2});
  EXPECT_NEAR(area(m), 100.0, 1e-9);
  bool found = false;
  for (size_t v = 4; v < m.size(); ++v) found = found || (m.x[v] == 5.0 && m.y[v] == 5.0);
  EXPECT_TRUE(found);
  EXPECT_EQ(m.tri.size() % 3, 0u);
}

}  // namespace
}  // namespace r3dm
