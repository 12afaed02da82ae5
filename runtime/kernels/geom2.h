#pragma once
// Small 2-D geometry that the compiler (footprint checks, plan-space regions) and the kernels
// (height operators, ring simplification, the triangulation) share: one formula each, so both
// layers agree to the bit on what is inside and how far.
#include <algorithm>
#include <array>
#include <vector>

namespace r3dm {

using P2 = std::array<double, 2>;

// Twice the signed area of (a, b, c): > 0 counter-clockwise.
inline double orient2(const P2& a, const P2& b, const P2& c) {
  return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}
inline bool lex_less2(const P2& a, const P2& b) { return a[0] != b[0] ? a[0] < b[0] : a[1] < b[1]; }

// Even-odd test of p against a ring (closed implicitly, either orientation).
inline bool point_in_ring(const P2& p, const std::vector<P2>& r) {
  bool in = false;
  for (size_t i = 0, j = r.size() - 1; i < r.size(); j = i++)
    if ((r[i][1] > p[1]) != (r[j][1] > p[1]) &&
        p[0] < (r[j][0] - r[i][0]) * (p[1] - r[i][1]) / (r[j][1] - r[i][1]) + r[i][0])
      in = !in;
  return in;
}

// Squared distance from p to segment a-b.
inline double seg_dist2(const P2& p, const P2& a, const P2& b) {
  const double dx = b[0] - a[0], dy = b[1] - a[1];
  const double l2 = dx * dx + dy * dy;
  double t = l2 > 0 ? ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2 : 0;
  t = std::clamp(t, 0.0, 1.0);
  const double ex = a[0] + t * dx - p[0], ey = a[1] + t * dy - p[1];
  return ex * ex + ey * ey;
}

}  // namespace r3dm
