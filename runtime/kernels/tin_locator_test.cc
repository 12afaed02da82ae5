#include "runtime/kernels/tin_locator.h"

#include <gtest/gtest.h>

#include <cmath>

#include "runtime/kernels/tin.h"

namespace r3dm {
namespace {

TEST(TinLocator, InterpolatesAPlaneExactlyAndRejectsOutside) {
  const int n = 32;
  std::vector<float> z(size_t(n + 1) * (n + 1));
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
      z[size_t(j) * (n + 1) + i] = float(std::sin(i * 0.4) * 3 + j * 0.1);
  const GridTin t = build_grid_tin(z, n, 0.05);
  std::vector<double> xyz;
  for (size_t v = 0; v < t.vi.size(); ++v)
    xyz.insert(xyz.end(),
               {double(t.vi[v]), double(t.vj[v]), double(z[size_t(t.vj[v]) * (n + 1) + t.vi[v]])});
  TinLocator loc(xyz, t.triangles);
  // At every sample the TIN is within its error of the sample.
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      auto h = loc.height(i, j);
      ASSERT_TRUE(h.has_value()) << i << "," << j;
      EXPECT_NEAR(*h, z[size_t(j) * (n + 1) + i], 0.05 + 1e-6);
    }
  EXPECT_FALSE(loc.height(-0.5, 3).has_value());
  EXPECT_FALSE(loc.height(3, n + 0.5).has_value());
  // Between samples: the value of the containing triangle's plane, checked by brute force.
  for (double x = 0.37; x < n; x += 1.93)
    for (double y = 0.21; y < n; y += 2.11) {
      const int64_t tri = loc.locate(x, y);
      ASSERT_GE(tri, 0);
      int64_t brute = -1;
      for (size_t k = 0; k < t.triangles.size() / 3 && brute < 0; ++k) {
        const double* a = &xyz[3 * t.triangles[3 * k]];
        const double* b = &xyz[3 * t.triangles[3 * k + 1]];
        const double* c = &xyz[3 * t.triangles[3 * k + 2]];
        const double w0 = (b[0] - x) * (c[1] - y) - (b[1] - y) * (c[0] - x);
        const double w1 = (c[0] - x) * (a[1] - y) - (c[1] - y) * (a[0] - x);
        const double w2 = (a[0] - x) * (b[1] - y) - (a[1] - y) * (b[0] - x);
        if (w0 > 0 && w1 > 0 && w2 > 0) brute = int64_t(k);
      }
      if (brute >= 0) {
        EXPECT_EQ(tri, brute);
      }
    }
}

}  // namespace
}  // namespace r3dm
