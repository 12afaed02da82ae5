#include "runtime/kernels/flat_merge.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "runtime/kernels/geom2.h"
#include "runtime/kernels/point_insert.h"
#include "runtime/kernels/test_meshes.h"
#include "runtime/kernels/tin_locator.h"

namespace r3dm {
namespace {

// An n x n grid of unit squares over [0, n]^2, z from the grid indices.
template <class Z>
WorldMesh grid(int n, Z z) {
  return test::grid(0, 0, n, 1.0, [&](double x, double y) { return z(int(x), int(y)); });
}

// The surface at random points is the same before and after; the result is a valid
// triangulation (test::expect_valid) that covers the square exactly once.
void expect_same_surface(const WorldMesh& before, const WorldMesh& after, double n) {
  const MeshSurface a(before), b(after);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.01, n - 0.01);
  for (int k = 0; k < 2000; ++k) {
    const double x = u(rng), y = u(rng);
    auto za = a.height(x, y), zb = b.height(x, y);
    ASSERT_TRUE(za && zb) << x << ", " << y;
    EXPECT_NEAR(*za, *zb, 1e-6) << x << ", " << y;
  }
  test::expect_valid(after, n * n);
  double sum = 0;
  for (size_t t = 0; t < after.tri.size(); t += 3) sum += test::signed_area(after, t);
  EXPECT_NEAR(sum, n * n, 1e-9) << "the square stays covered once";
}

TEST(FlatMerge, APlaneKeepsOnlyItsOutlineAndTheSurface) {
  const int n = 12;
  WorldMesh m = grid(n, [](int i, int j) { return 5 + 0.3 * i - 0.2 * j; });
  const WorldMesh before = m;
  std::vector<uint8_t> removed;
  const FlatMergeStats st = merge_flat(m, std::vector<uint8_t>(m.size(), 1), removed);
  EXPECT_EQ(st.removed, size_t((n - 1) * (n - 1))) << "every interior vertex";
  for (size_t v = 0; v < m.size(); ++v) {
    const bool border = m.x[v] == 0 || m.y[v] == 0 || m.x[v] == n || m.y[v] == n;
    EXPECT_EQ(removed[v] != 0, !border) << m.x[v] << ", " << m.y[v];
    EXPECT_EQ(m.z[v], before.z[v]) << "no vertex moves";
  }
  for (uint32_t i : m.tri) EXPECT_FALSE(removed[i]) << "removed vertices are unreferenced";
  EXPECT_EQ(m.tri.size() / 3, size_t(4 * n - 2))
      << "a fan-free triangulation of 4n boundary vertices";
  expect_same_surface(before, m, n);
}

TEST(FlatMerge, KeepsBumpsCreasesNonCandidatesAndTextureSeams) {
  const int n = 10;
  // A bump at (3, 3), a crease along x = 7; flat elsewhere.
  WorldMesh m = grid(n, [](int i, int j) {
    return (i == 3 && j == 3 ? 1.0 : 0.0) + (i > 7 ? 0.5 * (i - 7) : 0.0);
  });
  m.u[size_t(5 * (n + 1) + 5)] += 0.01f;  // a texture seam at (5, 5)
  std::vector<uint8_t> candidate(m.size(), 1), removed;
  candidate[size_t(2 * (n + 1) + 2)] = 0;  // (2, 2): not moved by an edit
  const WorldMesh before = m;
  merge_flat(m, candidate, removed);
  auto gone = [&](int i, int j) { return removed[size_t(j * (n + 1) + i)] != 0; };
  EXPECT_FALSE(gone(3, 3)) << "the bump";
  EXPECT_FALSE(gone(7, 4)) << "on the crease";
  EXPECT_FALSE(gone(5, 5)) << "the texture seam";
  EXPECT_FALSE(gone(2, 2)) << "not a candidate";
  EXPECT_TRUE(gone(5, 8)) << "flat around";
  EXPECT_TRUE(gone(9, 5)) << "on the sloped plane beyond the crease";
  expect_same_surface(before, m, n);
}

TEST(FlatMerge, DeterministicAndLocal) {
  const int n = 16;
  auto z = [](int i, int j) { return i < 8 ? 2.0 : 2.0 + 0.1 * (i - 8) * (j % 3); };
  WorldMesh a = grid(n, z), b = grid(n, z);
  std::vector<uint8_t> ra, rb;
  merge_flat(a, std::vector<uint8_t>(a.size(), 1), ra);
  merge_flat(b, std::vector<uint8_t>(b.size(), 1), rb);
  EXPECT_EQ(a.tri, b.tri);
  EXPECT_EQ(ra, rb);
}

// The largest vertical difference between two meshes of the same square at random points.
// The largest vertical difference between two meshes of the same square, at random points and
// at a's vertices (where, with b's vertices and the crossings of their edges, the largest is).
double max_difference(const WorldMesh& a, const WorldMesh& b, double n, int points = 4000) {
  const MeshSurface sa(a), sb(b);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.001, n - 0.001);
  double worst = 0;
  auto at = [&](double x, double y) {
    auto za = sa.height(x, y), zb = sb.height(x, y);
    worst = std::max(worst, za && zb ? std::fabs(*za - *zb) : 1e300);
  };
  for (int k = 0; k < points; ++k) at(u(rng), u(rng));
  for (size_t v = 0; v < a.size(); ++v) at(a.x[v], a.y[v]);
  return worst;
}

TEST(ThinWithin, StaysWithinItsBudgetWhereverSampled) {
  const int n = 24;
  WorldMesh m = test::grid(0, 0, n, 1.0, [](double x, double y) {  // smooth, with 3 cm of noise
    return 3 * std::sin(0.35 * x) * std::cos(0.25 * y) + 0.02 * x * y +
           0.03 * std::sin(12.9898 * x + 78.233 * y);
  });
  const WorldMesh before = m;
  for (double budget : {0.01, 0.1, 0.5}) {
    WorldMesh t = before;
    std::vector<uint8_t> removed;
    const FlatMergeStats st = thin_within(t, std::vector<double>(t.size(), budget), removed, 1.0);
    EXPECT_GT(st.removed, 0u) << budget;
    EXPECT_LE(max_difference(before, t, n), budget + 1e-9) << "the summed bound holds";
    test::expect_valid(t, double(n * n));
    for (uint32_t i : t.tri) EXPECT_FALSE(removed[i]);
    m = t;
  }
  // On a bowl every fill lies above the surface it replaces, so the errors of successive
  // removals add up: the bound must be the sum, not each step's own difference.
  WorldMesh bowl = test::grid(0, 0, n, 1.0, [](double x, double y) {
    return 0.02 * ((x - 12) * (x - 12) + (y - 12) * (y - 12));
  });
  const WorldMesh bowl0 = bowl;
  std::vector<uint8_t> rb;
  thin_within(bowl, std::vector<double>(bowl.size(), 0.1), rb, 1.0);
  EXPECT_LE(max_difference(bowl0, bowl, n), 0.1 + 1e-9);
  EXPECT_LE(max_difference(bowl, bowl0, n), 0.1 + 1e-9);
  // A larger budget removes more; none removes the outline.
  std::vector<uint8_t> r1, r2;
  WorldMesh a = before, b = before;
  const size_t k1 = thin_within(a, std::vector<double>(a.size(), 0.05), r1, 1.0).removed;
  const size_t k2 = thin_within(b, std::vector<double>(b.size(), 0.5), r2, 1.0).removed;
  EXPECT_LT(k1, k2);
  for (size_t v = 0; v < before.size(); ++v)
    if (before.x[v] == 0 || before.y[v] == 0 || before.x[v] == n || before.y[v] == n) {
      EXPECT_FALSE(r2[v]);
    }
}

TEST(ThinWithin, AnExactInsideKeepsItsEdgeAndHeightBesideALossyBand) {
  // A flattened square [6, 18]^2 at z = 1 (exact, 1e-6) inside a wavy band (budget 0.3).
  const int n = 24;
  auto inside = [](double x, double y) { return x >= 6 && x <= 18 && y >= 6 && y <= 18; };
  WorldMesh m = test::grid(0, 0, n, 1.0, [&](double x, double y) {
    return inside(x, y) ? 1.0 : 1.0 + 0.4 * std::sin(0.9 * x) * std::sin(0.7 * y);
  });
  std::vector<double> tol(m.size());
  for (size_t v = 0; v < m.size(); ++v) tol[v] = inside(m.x[v], m.y[v]) ? 1e-6 : 0.3;
  const WorldMesh before = m;
  std::vector<uint8_t> removed;
  thin_within(m, tol, removed, 1.0);
  test::expect_valid(m, double(n * n));
  const MeshSurface s(m), s0(before);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.001, n - 0.001);
  for (int k = 0; k < 4000; ++k) {
    const double x = u(rng), y = u(rng);
    const double z = *s.height(x, y), z0 = *s0.height(x, y);
    if (inside(x, y))
      ASSERT_NEAR(z, 1.0, 1e-6) << x << ", " << y;
    else
      ASSERT_LE(std::fabs(z - z0), 0.3 + 1e-9) << x << ", " << y;
  }
  size_t edge_gone = 0, inner_gone = 0, band_gone = 0;
  for (size_t v = 0; v < m.size(); ++v) {
    const double x = before.x[v], y = before.y[v];
    const bool edge = inside(x, y) && (x == 6 || x == 18 || y == 6 || y == 18);
    (edge ? edge_gone : inside(x, y) ? inner_gone : band_gone) += removed[v];
  }
  EXPECT_GT(edge_gone, 20u) << "straight runs of the edge thin to their corners";
  EXPECT_EQ(inner_gone, size_t(11 * 11)) << "the whole inside";
  EXPECT_GT(band_gone, 50u);
}

TEST(SimplifyRing, KeepsCornersDropsNoiseAndSmallRings) {
  std::vector<std::array<double, 2>> ring;
  for (int k = 0; k < 40; ++k) {  // a 20 m square, 10 points a side, 2 cm of noise
    const double t = (k % 10) * 2.0, e = (k % 3) * 0.01;
    const int side = k / 10;
    ring.push_back(side == 0   ? std::array<double, 2>{t, e}
                   : side == 1 ? std::array<double, 2>{20 + e, t}
                   : side == 2 ? std::array<double, 2>{20 - t, 20 + e}
                               : std::array<double, 2>{e, 20 - t});
  }
  const auto s = simplify_ring(ring, 0.5, 1.0);
  EXPECT_EQ(s.size(), 4u);
  EXPECT_TRUE(simplify_ring(ring, 0.5, 25.0).empty()) << "smaller than the spacing";
  EXPECT_GT(simplify_ring(ring, 0.005, 1.0).size(), 20u) << "a tolerance below the noise keeps it";
}

// Where no flip is called for (points on a grid's own diagonals and edges), inserting points
// changes nothing of the surface, and never the border.
TEST(InsertPoints, SurfaceUnchangedBorderUntouched) {
  const int n = 8;
  WorldMesh m = grid(n, [](int i, int j) { return std::sin(i) + 0.5 * j; });
  const WorldMesh before = m;
  const size_t added = insert_points(
      m, {{2.5, 3.25}, {4.0, 4.5}, {3.0, 3.0}, {0.0, 4.2}, {8.0, 1.5}, {-1.0, 2.0}, {0.05, 2.0}},
      {0, 0, double(n), double(n)}, 0.1);
  EXPECT_EQ(added, 2u) << "inside, on an edge; not on a vertex, the border, the band or outside";
  for (size_t v = before.size(); v < m.size(); ++v)
    EXPECT_TRUE(m.x[v] > 0 && m.x[v] < n && m.y[v] > 0 && m.y[v] < n);
  expect_same_surface(before, m, n);
}

// Many points inserted into one big pair of triangles: each connects to its close neighbours
// (Delaunay flips), not through slivers to the square's far corners, so a surface the points
// alone carry follows them; texture coordinates stay what the affine mapping gives.
TEST(InsertPoints, CloseRowsOfPointsMakeASurfaceOfTheirOwn) {
  WorldMesh m = test::grid(0, 0, 1, 64.0, [](double, double) { return 0.0; });
  std::vector<std::array<double, 2>> pts;
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 12; ++j) pts.push_back({20.3 + 2.0 * i, 17.7 + 2.0 * j});
  const size_t added = insert_points(m, pts, {0, 0, 64, 64}, 0.5);
  ASSERT_EQ(added, pts.size());
  test::expect_valid(m, 64.0 * 64.0);
  // Empty circumcircles: no vertex strictly inside any triangle's circle (Delaunay).
  auto p = [&](uint32_t v) { return std::array<double, 2>{m.x[v], m.y[v]}; };
  for (size_t t = 0; t < m.tri.size(); t += 3) {
    const auto a = p(m.tri[t]), b = p(m.tri[t + 1]), c = p(m.tri[t + 2]);
    const double d = 2 * orient2(a, b, c);
    const double ux = ((a[0] * a[0] + a[1] * a[1]) * (b[1] - c[1]) +
                       (b[0] * b[0] + b[1] * b[1]) * (c[1] - a[1]) +
                       (c[0] * c[0] + c[1] * c[1]) * (a[1] - b[1])) /
                      d,
                 uy = ((a[0] * a[0] + a[1] * a[1]) * (c[0] - b[0]) +
                       (b[0] * b[0] + b[1] * b[1]) * (a[0] - c[0]) +
                       (c[0] * c[0] + c[1] * c[1]) * (b[0] - a[0])) /
                      d;
    const double r = std::hypot(a[0] - ux, a[1] - uy);
    for (size_t v = 0; v < m.size(); ++v)
      EXPECT_GE(std::hypot(m.x[v] - ux, m.y[v] - uy), r * (1 - 1e-6)) << "triangle " << t / 3;
  }
  for (size_t v = 0; v < m.size(); ++v) {
    EXPECT_NEAR(m.u[v], m.x[v] / 64.0, 1e-6);
    EXPECT_NEAR(m.v[v], m.y[v] / 64.0, 1e-6);
  }
  // Raise the points alone: between them the surface is theirs, not a ramp to the corners.
  for (size_t v = 4; v < m.size(); ++v) m.z[v] = 10;
  const MeshSurface s(m);
  for (double x = 21.0; x < 42.0; x += 0.5)
    for (double y = 18.5; y < 39.5; y += 0.5)
      EXPECT_NEAR(*s.height(x, y), 10.0, 1e-9) << x << "," << y;
}

}  // namespace
}  // namespace r3dm
