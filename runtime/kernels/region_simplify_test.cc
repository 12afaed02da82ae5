#include "runtime/kernels/region_simplify.h"

#include <gtest/gtest.h>

#include <map>

namespace r3dm {
namespace {

// A 16 x 16 grid of 1 m cells, z = 0 inside [4, 12]^2 (flat) and a gentle slope
// outside.
WorldMesh grid16() {
  WorldMesh m;
  for (int j = 0; j <= 16; ++j)
    for (int i = 0; i <= 16; ++i) {
      const bool flat = i >= 4 && i <= 12 && j >= 4 && j <= 12;
      m.add(i, j, flat ? 0.0 : 0.01 * (i + j), float(i) / 16, float(j) / 16);
    }
  for (int j = 0; j < 16; ++j)
    for (int i = 0; i < 16; ++i) {
      const uint32_t a = uint32_t(j * 17 + i), b = a + 1, c = a + 18, d = a + 17;
      m.tri.insert(m.tri.end(), {a, b, c, a, c, d});
    }
  return m;
}

TEST(RegionSimplify, FlatZoneCollapsesOutlineAndOtherZonesStay) {
  WorldMesh m = grid16();
  const WorldMesh before = m;
  std::vector<uint32_t> zone(m.tri.size() / 3, 0);
  for (size_t t = 0; t < zone.size(); ++t) {
    bool flat = true;
    for (size_t k = 0; k < 3; ++k) flat = flat && m.z[m.tri[3 * t + k]] == 0.0;
    zone[t] = flat ? 1 : 0;
  }
  const size_t removed = simplify_zones(m, zone, 0.01);
  // 128 flat triangles, 49 interior vertices: all gone, the 32 outline vertices need 30.
  EXPECT_EQ(removed, 98u);
  EXPECT_EQ(m.x, before.x);  // no vertex moved or removed
  EXPECT_EQ(m.z, before.z);
  // Zone 0 triangles all still there, and the flat square's outline edges still
  // used.
  std::map<std::pair<uint32_t, uint32_t>, int> edges;
  for (size_t t = 0; t < m.tri.size(); t += 3)
    for (size_t k = 0; k < 3; ++k) ++edges[{m.tri[t + k], m.tri[t + (k + 1) % 3]}];
  for (size_t t = 0; t < zone.size(); ++t) {
    if (zone[t] != 0) continue;
    for (size_t k = 0; k < 3; ++k)
      EXPECT_EQ(edges.count({before.tri[3 * t + k], before.tri[3 * t + (k + 1) % 3]}), 1u);
  }
  double area = 0;
  for (size_t t = 0; t < m.tri.size(); t += 3) {
    const uint32_t a = m.tri[t], b = m.tri[t + 1], c = m.tri[t + 2];
    const double o = (m.x[b] - m.x[a]) * (m.y[c] - m.y[a]) - (m.y[b] - m.y[a]) * (m.x[c] - m.x[a]);
    EXPECT_GE(o, 0);  // never folded (zero-area slivers on the straight outline may remain)
    area += 0.5 * o;
  }
  EXPECT_NEAR(area, 256.0, 1e-9);  // no hole, no overlap
}

}  // namespace
}  // namespace r3dm
