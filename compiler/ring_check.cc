#include "compiler/ring_check.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "compiler/geos_handle.h"

namespace r3dm {

namespace {

GEOSCoordSequence* sequence(const Ring& r, bool close) {
  const size_t n = r.size() + (close ? 1 : 0);
  GEOSCoordSequence* s = GEOSCoordSeq_create_r(geos(), unsigned(n), 2);
  for (size_t i = 0; i < n; ++i)
    GEOSCoordSeq_setXY_r(geos(), s, unsigned(i), r[i % r.size()][0], r[i % r.size()][1]);
  return s;
}

double cross(const Point2& o, const Point2& a, const Point2& b) {
  return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

double distance_to_segment(const Point2& p, const Point2& a, const Point2& b) {
  const double dx = b[0] - a[0], dy = b[1] - a[1];
  const double len2 = dx * dx + dy * dy;
  double t = len2 > 0 ? ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2 : 0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(p[0] - (a[0] + t * dx), p[1] - (a[1] + t * dy));
}

}  // namespace

bool segments_intersect(const Point2& a, const Point2& b, const Point2& c, const Point2& d) {
  const double d1 = cross(c, d, a), d2 = cross(c, d, b), d3 = cross(a, b, c), d4 = cross(a, b, d);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0)))
    return true;
  auto on = [](const Point2& p, const Point2& q, const Point2& r) {
    return std::min(p[0], q[0]) <= r[0] && r[0] <= std::max(p[0], q[0]) &&
           std::min(p[1], q[1]) <= r[1] && r[1] <= std::max(p[1], q[1]);
  };
  return (d1 == 0 && on(c, d, a)) || (d2 == 0 && on(c, d, b)) || (d3 == 0 && on(a, b, c)) ||
         (d4 == 0 && on(a, b, d));
}

RingCrossing ring_crossing(const Ring& r) {
  RingCrossing out;
  const size_t n = r.size();
  if (n < 3) return out;
  GEOSGeometry* shell = GEOSGeom_createLinearRing_r(geos(), sequence(r, true));
  if (!shell) return out;
  Geom poly(GEOSGeom_createPolygon_r(geos(), shell, nullptr, 0));
  if (!poly) return out;
  char* reason = nullptr;
  GEOSGeometry* location = nullptr;
  const char valid = GEOSisValidDetail_r(geos(), poly.get(), 0, &reason, &location);
  Geom loc(location);
  if (valid == 1) {
    GEOSFree_r(geos(), reason);
    return out;
  }
  out.found = true;
  out.reason = reason ? reason : "invalid";
  GEOSFree_r(geos(), reason);
  if (loc) {
    GEOSGeomGetX_r(geos(), loc.get(), &out.at[0]);
    GEOSGeomGetY_r(geos(), loc.get(), &out.at[1]);
  }
  // The edges through the reported point: the few nearest to it, tested pairwise (O(n)).
  std::vector<std::pair<double, size_t>> near;
  near.reserve(n);
  for (size_t i = 0; i < n; ++i)
    near.push_back({distance_to_segment(out.at, r[i], r[(i + 1) % n]), i});
  const size_t k = std::min<size_t>(n, 16);
  std::partial_sort(near.begin(), near.begin() + long(k), near.end());
  for (size_t x = 0; x < k && !out.has_edges; ++x)
    for (size_t y = x + 1; y < k; ++y) {
      const size_t i = std::min(near[x].second, near[y].second),
                   j = std::max(near[x].second, near[y].second);
      if (j == i + 1 || (i == 0 && j == n - 1)) continue;  // neighbours share a vertex
      if (segments_intersect(r[i], r[(i + 1) % n], r[j], r[(j + 1) % n])) {
        out.has_edges = true, out.a = i, out.b = j;
        break;
      }
    }
  return out;
}

bool rings_meet(const Ring& a, const Ring& b) {
  if (a.size() < 2 || b.size() < 2) return false;
  Geom la(GEOSGeom_createLineString_r(geos(), sequence(a, true)));
  Geom lb(GEOSGeom_createLineString_r(geos(), sequence(b, true)));
  if (!la || !lb) return false;
  return GEOSIntersects_r(geos(), la.get(), lb.get()) == 1;
}

RingRelation relate_rings(const Ring& a, const Ring& b) {
  if (a.size() < 3 || b.size() < 3) return RingRelation::kOverlap;
  auto polygon = [](const Ring& r) {
    GEOSGeometry* shell = GEOSGeom_createLinearRing_r(geos(), sequence(r, true));
    return Geom(shell ? GEOSGeom_createPolygon_r(geos(), shell, nullptr, 0) : nullptr);
  };
  Geom pa = polygon(a), pb = polygon(b);
  if (!pa || !pb) return RingRelation::kOverlap;
  char* m = GEOSRelate_r(geos(), pa.get(), pb.get());
  if (!m) return RingRelation::kOverlap;
  const std::string de9im(m);
  GEOSFree_r(geos(), m);
  if (de9im.size() != 9) return RingRelation::kOverlap;
  // (DE-9IM, a's interior, boundary, exterior by b's: boundaries meet in points at most.)
  const bool points_only = de9im[4] == 'F' || de9im[4] == '0';
  if (!points_only) return RingRelation::kOverlap;
  if (de9im[0] != 'F' && de9im[6] == 'F' && de9im[7] == 'F') return RingRelation::kInside;
  if (de9im[0] == 'F') return RingRelation::kApart;
  return RingRelation::kOverlap;
}

}  // namespace r3dm
