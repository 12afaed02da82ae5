#include "compiler/region.h"

#include <algorithm>
#include <cmath>

#include "compiler/footprint.h"

namespace r3dm {

bool in_polygon(const PlanPoint& p, const PlanPolygon& poly) {
  if (!point_in_ring(p, poly.outer)) return false;
  for (const auto& h : poly.holes)
    if (point_in_ring(p, h)) return false;
  return true;
}

// Does the square [x0,x1]x[y0,y1] come within `blend` of the polygons (or overlap them)?
bool square_touches(const std::vector<PlanPolygon>& polys, double x0, double y0, double x1,
                    double y1, double blend) {
  const PlanPoint c{0.5 * (x0 + x1), 0.5 * (y0 + y1)};
  for (const PlanPolygon& p : polys) {
    if (in_polygon(c, p)) return true;
    auto ring_touch = [&](const std::vector<PlanPoint>& r) {
      for (size_t i = 0; i < r.size(); ++i) {
        const PlanPoint& a = r[i];
        const PlanPoint& b = r[(i + 1) % r.size()];
        // Edge inside the grown square?
        if (std::max(a[0], b[0]) < x0 - blend || std::min(a[0], b[0]) > x1 + blend ||
            std::max(a[1], b[1]) < y0 - blend || std::min(a[1], b[1]) > y1 + blend)
          continue;
        if (a[0] >= x0 && a[0] <= x1 && a[1] >= y0 && a[1] <= y1) return true;
        // Distance from the square's corners and edges to the segment.
        const PlanPoint corners[4] = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
        for (int k = 0; k < 4; ++k) {
          if (seg_dist2(corners[k], a, b) <= blend * blend) return true;
          if (seg_dist2(a, corners[k], corners[(k + 1) % 4]) <= blend * blend) return true;
          if (seg_dist2(b, corners[k], corners[(k + 1) % 4]) <= blend * blend) return true;
        }
        // Proper crossing of the segment with a square edge.
        for (int k = 0; k < 4; ++k) {
          const PlanPoint& c0 = corners[k];
          const PlanPoint& c1 = corners[(k + 1) % 4];
          auto orient = [](const PlanPoint& o, const PlanPoint& u, const PlanPoint& v) {
            return (u[0] - o[0]) * (v[1] - o[1]) - (u[1] - o[1]) * (v[0] - o[0]);
          };
          const double d1 = orient(c0, c1, a), d2 = orient(c0, c1, b), d3 = orient(a, b, c0),
                       d4 = orient(a, b, c1);
          if (((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0))) return true;
        }
      }
      return false;
    };
    if (ring_touch(p.outer)) return true;
    for (const auto& h : p.holes)
      if (ring_touch(h)) return true;
  }
  return false;
}

std::vector<PlanPoint> convex_hull(std::vector<PlanPoint> p) {
  std::sort(p.begin(), p.end());
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  std::vector<PlanPoint> h(2 * p.size());
  size_t k = 0;
  auto cross = [](const PlanPoint& o, const PlanPoint& a, const PlanPoint& b) {
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
  };
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;  // counter-clockwise
}

// A convex counter-clockwise ring grown outwards by `d` (mitred corners).
std::vector<PlanPoint> grow_convex(const std::vector<PlanPoint>& r, double d) {
  if (d <= 0 || r.size() < 3) return r;
  std::vector<PlanPoint> o;
  const size_t n = r.size();
  for (size_t i = 0; i < n; ++i) {
    const PlanPoint& a = r[(i + n - 1) % n];
    const PlanPoint& b = r[i];
    const PlanPoint& c = r[(i + 1) % n];
    auto normal = [](const PlanPoint& u, const PlanPoint& v) {
      const double dx = v[0] - u[0], dy = v[1] - u[1], l = std::hypot(dx, dy);
      return PlanPoint{dy / l, -dx / l};  // outward for counter-clockwise rings
    };
    const PlanPoint n1 = normal(a, b), n2 = normal(b, c);
    const double k = d / std::max(0.2, 1 + n1[0] * n2[0] + n1[1] * n2[1]);
    o.push_back({b[0] + (n1[0] + n2[0]) * k, b[1] + (n1[1] + n2[1]) * k});
  }
  return o;
}

}  // namespace r3dm
