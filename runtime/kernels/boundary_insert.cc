#include "runtime/kernels/boundary_insert.h"

#include <algorithm>
#include <cmath>

namespace r3dm {

using P2 = std::array<double, 2>;

uint32_t WorldMesh::add(double px, double py, double pz, float pu, float pv) {
  x.push_back(px), y.push_back(py), z.push_back(pz), u.push_back(pu), v.push_back(pv);
  return uint32_t(x.size() - 1);
}

std::vector<std::array<P2, 2>> boundary_segments(const std::vector<std::vector<P2>>& rings,
                                                 double blend, double arc_step) {
  std::vector<std::array<P2, 2>> segs;
  for (const auto& r : rings) {
    const size_t n = r.size();
    for (size_t i = 0; i < n; ++i) segs.push_back({r[i], r[(i + 1) % n]});
    if (blend < 0) continue;
    const double out = std::max(blend, kWallWidth);
    // Outward normal of edge a->b is its right side for counter-clockwise outer rings and
    // clockwise holes alike (the region is on the left of both).
    auto normal = [](const P2& a, const P2& b) {
      const double dx = b[0] - a[0], dy = b[1] - a[1], l = std::hypot(dx, dy);
      return P2{dy / l, -dx / l};
    };
    for (size_t i = 0; i < n; ++i) {
      const P2& a = r[i];
      const P2& b = r[(i + 1) % n];
      const P2& c = r[(i + 2) % n];
      const P2 n1 = normal(a, b), n2 = normal(b, c);
      segs.push_back(
          {P2{a[0] + out * n1[0], a[1] + out * n1[1]}, P2{b[0] + out * n1[0], b[1] + out * n1[1]}});
      const double turn = (b[0] - a[0]) * (c[1] - b[1]) - (b[1] - a[1]) * (c[0] - b[0]);
      if (turn <= 0) continue;  // concave corner: the parallel edges overlap inside the band
      double a1 = std::atan2(n1[1], n1[0]), a2 = std::atan2(n2[1], n2[0]);
      while (a2 < a1) a2 += 2 * M_PI;  // at a convex (left) turn the normal turns left too
      const int steps = std::max(1, int(std::ceil((a2 - a1) / arc_step)));
      // Around the circle, not inside it: chords at radius out / cos(half the step) touch the
      // circle, so no point of the band (distance < blend) lies beyond the curve; short radial
      // pieces join them to the straight edges.
      const double rad = out / std::cos(0.5 * (a2 - a1) / steps);
      P2 prev{b[0] + out * n1[0], b[1] + out * n1[1]};
      for (int s = 0; s <= steps; ++s) {
        const double ang = a1 + (a2 - a1) * s / steps;
        const P2 cur{b[0] + rad * std::cos(ang), b[1] + rad * std::sin(ang)};
        segs.push_back({prev, cur});
        prev = cur;
      }
      segs.push_back({prev, P2{b[0] + out * n2[0], b[1] + out * n2[1]}});
    }
  }
  return segs;
}

double boundary_reach(double blend, double arc_step) {
  if (blend < 0) return 0;
  // (A tiny margin over the chords' corners: a crossing computed a rounding error outside still
  // finds both tiles.)
  return std::max(blend, kWallWidth) / std::cos(0.5 * arc_step) + 1e-6;
}

}  // namespace r3dm
