#include "compiler/diff/footprint_diff.h"

#include <geos_c.h>

#include <cmath>
#include <map>
#include <memory>
#include <utility>

#include "compiler/footprint.h"

namespace r3dm {

namespace {

GEOSContextHandle_t geos() {
  struct Handle {
    GEOSContextHandle_t h = GEOS_init_r();
    ~Handle() { GEOS_finish_r(h); }
  };
  thread_local Handle handle;  // GEOS contexts are not shared between threads
  return handle.h;
}

struct GeomDeleter {
  void operator()(GEOSGeometry* g) const { GEOSGeom_destroy_r(geos(), g); }
};
using Geom = std::unique_ptr<GEOSGeometry, GeomDeleter>;

// The outline as a MultiLineString of closed rings: the distance between outlines is what a
// reviewer calls "how far the footprint moved" (a polygon's interior would hide shrinkage).
Geom outline(const std::vector<Polygon>& polygons) {
  std::vector<GEOSGeometry*> lines;
  auto add = [&](const Ring& r) {
    if (r.size() < 2) return;
    GEOSCoordSequence* s = GEOSCoordSeq_create_r(geos(), unsigned(r.size() + 1), 2);
    for (size_t i = 0; i <= r.size(); ++i)
      GEOSCoordSeq_setXY_r(geos(), s, unsigned(i), r[i % r.size()][0], r[i % r.size()][1]);
    lines.push_back(GEOSGeom_createLineString_r(geos(), s));
  };
  for (const Polygon& p : polygons) {
    add(p.outer);
    for (const Ring& h : p.holes) add(h);
  }
  return Geom(GEOSGeom_createCollection_r(geos(), GEOS_MULTILINESTRING, lines.data(),
                                          unsigned(lines.size())));
}

using VertexKey = std::pair<long long, long long>;

// Vertices by coordinates rounded to 1e-6 units: the same point written twice is one match.
std::map<VertexKey, size_t> vertex_counts(const std::vector<Polygon>& polygons, size_t& total) {
  std::map<VertexKey, size_t> m;
  auto add = [&](const Ring& r) {
    for (const Point2& p : r) {
      ++m[{std::llround(p[0] * 1e6), std::llround(p[1] * 1e6)}];
      ++total;
    }
  };
  for (const Polygon& p : polygons) {
    add(p.outer);
    for (const Ring& h : p.holes) add(h);
  }
  return m;
}

}  // namespace

double polygons_area(const std::vector<Polygon>& polygons) {
  double a = 0;
  for (const Polygon& p : polygons) {
    a += std::fabs(signed_area(p.outer));
    for (const Ring& h : p.holes) a -= std::fabs(signed_area(h));
  }
  return a;
}

FootprintMetrics compare_footprints(const std::vector<Polygon>& old_polygons,
                                    const std::vector<Polygon>& new_polygons) {
  FootprintMetrics m;
  m.area_old = polygons_area(old_polygons);
  m.area_new = polygons_area(new_polygons);
  const auto a = vertex_counts(old_polygons, m.vertices_old);
  const auto b = vertex_counts(new_polygons, m.vertices_new);
  for (const auto& [k, n] : b) {
    const auto it = a.find(k);
    const size_t had = it == a.end() ? 0 : it->second;
    if (n > had) m.vertices_added += n - had;
  }
  for (const auto& [k, n] : a) {
    const auto it = b.find(k);
    const size_t has = it == b.end() ? 0 : it->second;
    if (n > has) m.vertices_removed += n - has;
  }
  if (old_polygons.empty() || new_polygons.empty()) return m;
  Geom ga = outline(old_polygons), gb = outline(new_polygons);
  double d = 0;
  // Densified: a vertex slid along a straight edge moves the outline by nothing.
  if (ga && gb && GEOSHausdorffDistanceDensify_r(geos(), ga.get(), gb.get(), 0.05, &d) == 1)
    m.hausdorff = d;
  return m;
}

}  // namespace r3dm
