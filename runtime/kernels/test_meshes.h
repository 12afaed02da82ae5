#pragma once
// Meshes and checks the kernels' unit tests share (test code: gtest assertions).
#include <gtest/gtest.h>

#include <map>
#include <utility>

#include "runtime/kernels/boundary_insert.h"

namespace r3dm::test {

// A regular grid TIN over [x0, x0 + n*d] x [y0, y0 + n*d], diagonals alternating, u and v from
// 0 to 1 over it, z = z_of(x, y).
template <class Z>
WorldMesh grid(double x0, double y0, int n, double d, Z z_of) {
  WorldMesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
      m.add(x0 + i * d, y0 + j * d, z_of(x0 + i * d, y0 + j * d), float(i) / float(n),
            float(j) / float(n));
  auto id = [n](int i, int j) { return uint32_t(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const uint32_t a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), e = id(i, j + 1);
      if ((i + j) % 2)
        m.tri.insert(m.tri.end(), {a, b, c, a, c, e});
      else
        m.tri.insert(m.tri.end(), {a, b, e, b, c, e});
    }
  return m;
}

inline double signed_area(const WorldMesh& m, size_t t) {
  const uint32_t i = m.tri[t], j = m.tri[t + 1], k = m.tri[t + 2];
  return 0.5 * ((m.x[j] - m.x[i]) * (m.y[k] - m.y[i]) - (m.y[j] - m.y[i]) * (m.x[k] - m.x[i]));
}

// Every triangle counter-clockwise, total area kept, every edge shared by at most two triangles
// and each interior edge by exactly two in opposite directions (no T-junctions, no overlaps).
inline void expect_valid(const WorldMesh& m, double area) {
  double sum = 0;
  std::map<std::pair<uint32_t, uint32_t>, int> dir;
  for (size_t t = 0; t < m.tri.size(); t += 3) {
    EXPECT_GT(signed_area(m, t), 0) << "triangle " << t / 3;
    sum += signed_area(m, t);
    for (size_t k = 0; k < 3; ++k) ++dir[{m.tri[t + k], m.tri[t + (k + 1) % 3]}];
  }
  EXPECT_NEAR(sum, area, 1e-6 * area);
  for (const auto& [e, c] : dir) {
    EXPECT_EQ(c, 1) << "edge used twice in one direction";
    if (!dir.count({e.second, e.first})) {  // a boundary edge: on the square's outline
      const bool on = (m.x[e.first] == m.x[e.second]) || (m.y[e.first] == m.y[e.second]);
      EXPECT_TRUE(on) << "hole or T-junction at " << m.x[e.first] << "," << m.y[e.first];
    }
  }
}

}  // namespace r3dm::test
