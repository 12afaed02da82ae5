#include "runtime/kernels/target_contour.h"

#include <algorithm>

namespace r3dm {

std::vector<std::array<std::array<double, 2>, 2>> target_contour(const WorldMesh& m,
                                                                 const HeightOp& op) {
  std::vector<std::array<std::array<double, 2>, 2>> out;
  const std::array<double, 4> b = op.bounds();
  std::vector<int8_t> touched(m.size(), -1);  // (weights looked at once per vertex)
  auto touches = [&](uint32_t v) {
    if (touched[v] < 0) touched[v] = op.touches(m.x[v], m.y[v]) ? 1 : 0;
    return touched[v] == 1;
  };
  auto above = [&](uint32_t v) { return m.z[v] - (op.a * m.x[v] + op.b * m.y[v] + op.c); };
  for (size_t t = 0; t + 2 < m.tri.size(); t += 3) {
    const uint32_t v[3] = {m.tri[t], m.tri[t + 1], m.tri[t + 2]};
    bool near = false;
    for (uint32_t q : v)
      near = near || (m.x[q] >= b[0] && m.x[q] <= b[2] && m.y[q] >= b[1] && m.y[q] <= b[3]);
    if (!near || !(touches(v[0]) || touches(v[1]) || touches(v[2]))) continue;
    const double d[3] = {above(v[0]), above(v[1]), above(v[2])};
    std::array<std::array<double, 2>, 2> seg{};
    int n = 0;
    for (int k = 0; k < 3 && n <= 2; ++k) {
      if (d[k] == 0) {
        if (n < 2) seg[size_t(n)] = {m.x[v[k]], m.y[v[k]]};
        ++n;
        continue;
      }
      const int e = (k + 1) % 3;
      if (!((d[k] < 0 && d[e] > 0) || (d[k] > 0 && d[e] < 0))) continue;
      // (Ends in position order: the tile across the edge computes the same point.)
      uint32_t p = v[k], q = v[e];
      double dp = d[k], dq = d[e];
      if (std::make_pair(m.x[q], m.y[q]) < std::make_pair(m.x[p], m.y[p]))
        std::swap(p, q), std::swap(dp, dq);
      const double s = dp / (dp - dq);
      if (n < 2) seg[size_t(n)] = {m.x[p] + s * (m.x[q] - m.x[p]), m.y[p] + s * (m.y[q] - m.y[p])};
      ++n;
    }
    if (n == 2 && seg[0] != seg[1]) out.push_back(seg);
  }
  return out;
}

}  // namespace r3dm
