#include "runtime/kernels/ring_index.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "runtime/kernels/geom2.h"
#include "runtime/kernels/height_ops.h"

namespace r3dm {
namespace {

using P2 = std::array<double, 2>;

// A star-shaped ring with spiky, long and short edges, and points on its vertices and edges.
std::vector<P2> star(size_t n, std::mt19937& rng) {
  std::uniform_real_distribution<double> rad(20, 400);
  std::vector<P2> r;
  for (size_t i = 0; i < n; ++i) {
    const double a = 2 * M_PI * double(i) / double(n), d = i % 97 == 0 ? 900 : rad(rng);
    r.push_back({536000 + d * std::cos(a), 6475000 + d * std::sin(a)});
  }
  return r;
}

TEST(RingIndex, AnswersAsTheLinearScanBitForBit) {
  std::mt19937 rng(7);
  for (double reach : {1e-4, 3.0, 50.0}) {
    const std::vector<P2> r = star(3000, rng);
    const RingIndex idx(r, reach);
    std::uniform_real_distribution<double> ux(535000, 537000), uy(6474000, 6476000);
    std::vector<P2> pts;
    for (int k = 0; k < 20000; ++k) pts.push_back({ux(rng), uy(rng)});
    for (size_t i = 0; i < r.size(); i += 7) {
      pts.push_back(r[i]);
      pts.push_back(
          {0.5 * (r[i][0] + r[(i + 1) % r.size()][0]), 0.5 * (r[i][1] + r[(i + 1) % r.size()][1])});
      pts.push_back({r[i][0] + reach, r[i][1]});
    }
    for (const P2& p : pts) {
      ASSERT_EQ(idx.inside(p), point_in_ring(p, r)) << p[0] << " " << p[1];
      double best = 1e300;
      for (size_t i = 0; i < r.size(); ++i)
        best = std::min(best, seg_dist2(p, r[i], r[(i + 1) % r.size()]));
      const double got = idx.dist2(p);
      if (best <= reach * reach)
        ASSERT_EQ(got, best) << p[0] << " " << p[1];
      else
        ASSERT_GE(got, reach * reach);
    }
  }
}

TEST(RingIndex, HeightOpWeightsAreThoseOfTheUnindexedRing) {
  std::mt19937 rng(11);
  HeightOp big;
  big.outers.push_back(star(2000, rng));
  big.holes.push_back({{{536000, 6475000}, {535990, 6475005}, {535990, 6474995}}});
  big.blend = 6;
  // The same rings, but each under the index threshold: the plain loops of weight().
  auto reference = [&](double x, double y) {
    const auto& r = big.outers[0];
    double d2 = 1e300;
    bool inside = point_in_ring({x, y}, r) && !point_in_ring({x, y}, big.holes[0][0]);
    if (inside) return 1.0;
    for (size_t i = 0; i < r.size(); ++i)
      d2 = std::min(d2, seg_dist2({x, y}, r[i], r[(i + 1) % r.size()]));
    const auto& h = big.holes[0][0];
    for (size_t i = 0; i < h.size(); ++i)
      d2 = std::min(d2, seg_dist2({x, y}, h[i], h[(i + 1) % h.size()]));
    if (d2 <= kOnEdge * kOnEdge) return 1.0;
    if (d2 >= big.blend * big.blend) return 0.0;
    const double t = 1.0 - std::sqrt(d2) / big.blend;
    return t * t * (3 - 2 * t);
  };
  std::uniform_real_distribution<double> ux(535000, 537000), uy(6474000, 6476000);
  const HeightOp copy = big;  // a copy indexes afresh
  for (int k = 0; k < 20000; ++k) {
    const double x = ux(rng), y = uy(rng);
    ASSERT_EQ(big.weight(x, y), reference(x, y)) << x << " " << y;
    ASSERT_EQ(copy.weight(x, y), reference(x, y)) << x << " " << y;
  }
}

}  // namespace
}  // namespace r3dm
