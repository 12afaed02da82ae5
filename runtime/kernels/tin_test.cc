#include "runtime/kernels/tin.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace r3dm {
namespace {

std::vector<float> terrain(int n, double freq, uint32_t seed) {
  std::vector<float> z(size_t(n + 1) * size_t(n + 1));
  uint32_t s = seed;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      s = s * 1664525u + 1013904223u;
      z[size_t(j) * (n + 1) + i] = float(10 * std::sin(i * freq) * std::cos(j * freq * 0.7) +
                                         3 * std::sin(i * 0.9 + j * 1.3) + (s >> 24) / 255.0 * 0.4);
    }
  return z;
}

// Vertical distance from each sample to the TIN, by locating it in each triangle.
double max_error(const GridTin& t, const std::vector<float>& z, int n) {
  std::vector<double> best(z.size(), -1);
  for (size_t k = 0; k < t.triangles.size(); k += 3) {
    const int a = int(t.triangles[k]), b = int(t.triangles[k + 1]), c = int(t.triangles[k + 2]);
    const double ax = t.vi[a], ay = t.vj[a], bx = t.vi[b], by = t.vj[b], cx = t.vi[c], cy = t.vj[c];
    const double area = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
    EXPECT_GT(area, 0) << "triangle must be counter-clockwise and non-degenerate";
    auto zz = [&](int v) { return double(z[size_t(t.vj[v]) * (n + 1) + t.vi[v]]); };
    for (int j = int(std::min({ay, by, cy})); j <= int(std::max({ay, by, cy})); ++j)
      for (int i = int(std::min({ax, bx, cx})); i <= int(std::max({ax, bx, cx})); ++i) {
        const double w0 = (bx - i) * (cy - j) - (by - j) * (cx - i);
        const double w1 = (cx - i) * (ay - j) - (cy - j) * (ax - i);
        const double w2 = (ax - i) * (by - j) - (ay - j) * (bx - i);
        if (w0 < 0 || w1 < 0 || w2 < 0) continue;
        const double zi = (w0 * zz(a) + w1 * zz(b) + w2 * zz(c)) / area;
        best[size_t(j) * (n + 1) + i] = std::fabs(zi - z[size_t(j) * (n + 1) + i]);
      }
  }
  double worst = 0;
  for (double e : best) {
    EXPECT_GE(e, 0) << "a sample is covered by no triangle";
    worst = std::max(worst, e);
  }
  return worst;
}

TEST(GridTin, ErrorBoundHoldsAndCoversTheSquare) {
  for (int n : {8, 33, 64, 70}) {
    for (double tol : {0.05, 0.25, 1.0}) {
      const auto z = terrain(n, 0.21, 7);
      const GridTin t = build_grid_tin(z, n, tol);
      EXPECT_LE(max_error(t, z, n), tol + 1e-6) << "n=" << n << " tol=" << tol;
      // Euler: a triangulated square with V vertices, B on the border has 2V - B - 2 triangles.
      size_t border = 0;
      for (size_t v = 0; v < t.vi.size(); ++v)
        border += t.vi[v] == 0 || t.vj[v] == 0 || t.vi[v] == n || t.vj[v] == n;
      EXPECT_EQ(t.triangles.size() / 3, 2 * t.vi.size() - border - 2);
    }
  }
}

TEST(GridTin, FlatTerrainIsTwoTriangles) {
  const int n = 64;
  const std::vector<float> z(size_t(n + 1) * (n + 1), 5.0f);
  const GridTin t = build_grid_tin(z, n, 0.01);
  EXPECT_EQ(t.vi.size(), 4u);
  EXPECT_EQ(t.triangles.size(), 6u);
}

TEST(GridTin, BordersDependOnlyOnBorderSamples) {
  const int n = 64;
  auto a = terrain(n, 0.3, 1), b = terrain(n, 0.17, 2);
  // Same east border in a as west border in b, different interiors.
  for (int j = 0; j <= n; ++j) b[size_t(j) * (n + 1)] = a[size_t(j) * (n + 1) + n];
  const GridTin ta = build_grid_tin(a, n, 0.2), tb = build_grid_tin(b, n, 0.2);
  std::set<int> ea, wb;
  for (size_t v = 0; v < ta.vi.size(); ++v)
    if (ta.vi[v] == n) ea.insert(ta.vj[v]);
  for (size_t v = 0; v < tb.vi.size(); ++v)
    if (tb.vi[v] == 0) wb.insert(tb.vj[v]);
  EXPECT_EQ(ea, wb);
  EXPECT_GT(ea.size(), 2u);
}

TEST(GridTin, Deterministic) {
  const auto z = terrain(64, 0.3, 3);
  const GridTin a = build_grid_tin(z, 64, 0.1), b = build_grid_tin(z, 64, 0.1);
  EXPECT_EQ(a.vi, b.vi);
  EXPECT_EQ(a.vj, b.vj);
  EXPECT_EQ(a.triangles, b.triangles);
}

}  // namespace
}  // namespace r3dm
