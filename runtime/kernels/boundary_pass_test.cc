#include "runtime/kernels/boundary_pass.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>

#include "runtime/kernels/test_meshes.h"

namespace r3dm {
namespace {

WorldMesh grid(double x0, double y0, int n, double d) {
  return test::grid(x0, y0, n, d, [](double x, double y) { return 0.1 * x + 0.2 * y; });
}
using test::expect_valid;
using test::signed_area;

// The part of segment s inside triangle t is no longer than `tol` unless s runs along an edge.
bool crosses_interior(const WorldMesh& m, size_t t, const Segment2& s, double tol) {
  double lo = 0, hi = 1;  // Cyrus-Beck clip of s against the triangle
  for (size_t k = 0; k < 3; ++k) {
    const uint32_t a = m.tri[t + k], b = m.tri[t + (k + 1) % 3];
    const double ex = m.x[b] - m.x[a], ey = m.y[b] - m.y[a], len = std::hypot(ex, ey);
    // Inside: left of (a, b) by more than tol.
    const double f0 = (ex * (s[0][1] - m.y[a]) - ey * (s[0][0] - m.x[a])) / len - tol;
    const double f1 = (ex * (s[1][1] - m.y[a]) - ey * (s[1][0] - m.x[a])) / len - tol;
    if (f0 < 0 && f1 < 0) return false;
    if (f0 < 0)
      lo = std::max(lo, f0 / (f0 - f1));
    else if (f1 < 0)
      hi = std::min(hi, f0 / (f0 - f1));
  }
  const double l = std::hypot(s[1][0] - s[0][0], s[1][1] - s[0][1]);
  return (hi - lo) * l > tol;
}

std::vector<Segment2> ring(const std::vector<std::array<double, 2>>& r) {
  std::vector<Segment2> s;
  for (size_t i = 0; i < r.size(); ++i) s.push_back({r[i], r[(i + 1) % r.size()]});
  return s;
}

TEST(BoundaryPass, OverlappingRingsFollowEdgesAndKeepOldVertices) {
  WorldMesh m = grid(0, 0, 8, 8.0);
  const WorldMesh before = m;
  std::vector<Segment2> segs = ring({{5, 5}, {30, 7}, {28, 33}, {4, 29}});
  for (const auto& s : ring({{20, 20}, {50, 21}, {49, 50}, {19, 48}})) segs.push_back(s);
  for (const auto& s : ring({{30, 7}, {40, 8}, {38, 19}})) segs.push_back(s);  // shares a corner
  const BoundaryPassStats st = insert_boundaries(m, segs);
  EXPECT_EQ(st.walk_failures, 0u);
  EXPECT_GT(st.vertices_added, 10u);
  expect_valid(m, 64.0 * 64.0);
  for (size_t v = 0; v < before.size(); ++v) {
    EXPECT_EQ(m.x[v], before.x[v]);
    EXPECT_EQ(m.y[v], before.y[v]);
    EXPECT_EQ(m.z[v], before.z[v]);
  }
  for (size_t v = before.size(); v < m.size(); ++v)  // new vertices on the old plane
    EXPECT_NEAR(m.z[v], 0.1 * m.x[v] + 0.2 * m.y[v], 1e-9);
  for (size_t t = 0; t < m.tri.size(); t += 3)
    for (const auto& s : segs) EXPECT_FALSE(crosses_interior(m, t, s, 1e-3)) << t / 3;
}

TEST(BoundaryPass, CoincidentAndTouchingSegmentsShareVertices) {
  WorldMesh a = grid(0, 0, 8, 8.0), b = a;
  const auto r1 = ring({{10, 10}, {30, 10}, {30, 30}, {10, 30}});
  auto both = r1;
  for (const auto& s : ring({{30, 10}, {50, 10}, {50, 30}, {30, 30}})) both.push_back(s);
  for (const auto& s : r1) both.push_back(s);  // the same ring twice
  insert_boundaries(a, r1);
  insert_boundaries(b, both);
  expect_valid(b, 64.0 * 64.0);
  // The shared wall x = 30 and the repeated ring add no vertices of their own beyond the
  // second square's: count the vertices on x = 30 between y = 10 and 30.
  auto on_wall = [](const WorldMesh& m) {
    std::set<std::pair<double, double>> s;
    for (size_t v = 0; v < m.size(); ++v)
      if (std::fabs(m.x[v] - 30) < 1e-9 && m.y[v] >= 10 && m.y[v] <= 30) s.insert({m.x[v], m.y[v]});
    return s.size();
  };
  EXPECT_EQ(on_wall(a), on_wall(b));
  EXPECT_EQ(b.size() - a.size() <= 40, true);
}

TEST(BoundaryPass, NeighboursSplitTheirSharedBorderIdentically) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-20, 84);
  std::vector<Segment2> segs;
  for (int i = 0; i < 300; ++i) {
    const std::array<double, 2> p{u(rng), u(rng) * 0.6};
    segs.push_back({p, {p[0] + u(rng) * 0.3, p[1] + u(rng) * 0.3}});
  }
  segs.push_back(Segment2{{{64, 3}, {70, 9}}});   // an end exactly on the border
  segs.push_back(Segment2{{{60, 0}, {70, 10}}});  // through a border vertex of the south side
  WorldMesh a = grid(0, 0, 8, 8.0), b = grid(64, 0, 8, 8.0);
  std::vector<Segment2> rev(segs.rbegin(), segs.rend());  // order does not matter at borders
  EXPECT_EQ(insert_boundaries(a, segs).walk_failures, 0u);
  EXPECT_EQ(insert_boundaries(b, rev).walk_failures, 0u);
  expect_valid(a, 64.0 * 64.0);
  expect_valid(b, 64.0 * 64.0);
  auto border = [](const WorldMesh& m) {
    std::vector<std::array<double, 3>> s;
    for (size_t v = 0; v < m.size(); ++v)
      if (m.x[v] == 64) s.push_back({m.x[v], m.y[v], m.z[v]});
    std::sort(s.begin(), s.end());
    return s;
  };
  EXPECT_GT(border(a).size(), 9u);
  EXPECT_EQ(border(a), border(b));  // bit for bit
}

TEST(BoundaryPass, SameInputsSameMesh) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 64);
  std::vector<Segment2> segs;
  for (int i = 0; i < 200; ++i) segs.push_back(Segment2{{{u(rng), u(rng)}, {u(rng), u(rng)}}});
  WorldMesh a = grid(0, 0, 16, 4.0), b = a;
  insert_boundaries(a, segs);
  insert_boundaries(b, segs);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.tri, b.tri);
  expect_valid(a, 64.0 * 64.0);
  for (size_t t = 0; t < a.tri.size(); t += 3)
    for (const auto& s : segs) ASSERT_FALSE(crosses_interior(a, t, s, 1e-3)) << t / 3;
}

}  // namespace
}  // namespace r3dm

namespace r3dm {
namespace {

// Segments crossing the south and west borders at shallow angles (slopes in [lo, hi]).
std::vector<Segment2> shallow(double lo, double hi) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 64), slope(lo, hi);
  std::vector<Segment2> segs;
  for (int i = 0; i < 60; ++i) {
    const double x = u(rng), k = slope(rng);
    segs.push_back(Segment2{{{x - 30, -30 * k}, {x + 30, 30 * k}}});
    segs.push_back(Segment2{{{-30 * k, x - 30}, {30 * k, x + 30}}});
  }
  return segs;
}

TEST(BoundaryPass, NoVertexJustInsideTheOutline) {
  // A reader that takes a vertex within 1e-6 x the side of the outline for a border vertex
  // (inspect --check) must see none but real ones, down to grazing crossings (slope 1e-5: the
  // segment stays within a tenth of a millimetre of the border for metres).
  WorldMesh m = grid(0, 0, 8, 8.0);
  const auto segs = shallow(1e-5, 5e-2);
  EXPECT_EQ(insert_boundaries(m, segs).walk_failures, 0u);
  expect_valid(m, 64.0 * 64.0);
  for (size_t v = 0; v < m.size(); ++v) {
    const double d = std::min({m.x[v], 64 - m.x[v], m.y[v], 64 - m.y[v]});
    EXPECT_TRUE(d == 0 || d >= kBoundarySnap) << m.x[v] << "," << m.y[v];  // > 1e-6 x 64
  }
  // Away from the band the segments still run along edges.
  for (size_t t = 0; t < m.tri.size(); t += 3)
    for (const auto& s : segs) {
      Segment2 in = s;  // the part more than 1 mm inside (x and y > 1e-3)
      if (std::min(in[0][0], in[1][0]) < 1e-3 || std::min(in[0][1], in[1][1]) < 1e-3) continue;
      ASSERT_FALSE(crosses_interior(m, t, in, 1e-3)) << t / 3;
    }
}

// Footprints drawn by hand and nested or touching (a city's corrections): edges a few
// millimetres apart, and one vertex behind another within the snap distance. A walk along such
// a pile crosses thousands of slivers; it must still follow every segment (the footprint edge it
// lost left a 1.9 m dent in a flattened pad) and stay fast.
TEST(BoundaryPass, APileOfNearlyCoincidentEdgesIsFollowed) {
  WorldMesh m = grid(0, 0, 16, 4.0);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Segment2> segs;
  for (int k = 0; k < 60; ++k) {  // rectangles sharing their east edge within a centimetre
    const double x0 = 6 + 20 * u(rng), x1 = 40.5 + 0.01 * u(rng) + 1e-5 * k;
    const double y0 = 3 + 25 * u(rng), y1 = y0 + 5 + 28 * u(rng);
    for (const auto& s : ring({{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}})) segs.push_back(s);
  }
  for (int k = 0; k < 60; ++k) {  // and lines across the pile at all angles
    const double a = 3.14159 * u(rng), cx = 40.5 + 2 * (u(rng) - 0.5), cy = 10 + 40 * u(rng);
    const double r = 3 + 10 * u(rng);
    segs.push_back({{{cx - r * std::cos(a), cy - r * std::sin(a)},
                     {cx + r * std::cos(a), cy + r * std::sin(a)}}});
  }
  const BoundaryPassStats st = insert_boundaries(m, segs);
  EXPECT_EQ(st.walk_failures, 0u);
  expect_valid(m, 64.0 * 64.0);
  size_t crossing = 0;
  for (size_t t = 0; t < m.tri.size(); t += 3)
    for (const auto& s : segs) crossing += crosses_interior(m, t, s, 1e-3);
  EXPECT_EQ(crossing, 0u);
}

}  // namespace
}  // namespace r3dm
