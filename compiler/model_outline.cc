#include "compiler/model_outline.h"

#include <algorithm>
#include <cmath>

#include "compiler/footprint.h"
#include "compiler/geos_handle.h"

namespace r3dm {

namespace {

// One triangle as a GEOS polygon; nullptr for one seen edge-on (below 1 mm^2 from above).
GEOSGeometry* triangle(const double* a, const double* b, const double* c) {
  const double area2 = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
  if (std::fabs(area2) < 2e-6) return nullptr;
  GEOSCoordSequence* s = GEOSCoordSeq_create_r(geos(), 4, 2);
  const double* p[4] = {a, b, c, a};
  for (unsigned i = 0; i < 4; ++i) GEOSCoordSeq_setXY_r(geos(), s, i, p[i][0], p[i][1]);
  return GEOSGeom_createPolygon_r(geos(), GEOSGeom_createLinearRing_r(geos(), s), nullptr, 0);
}

std::vector<PlanPoint> ring_points(const GEOSGeometry* ring, bool ccw) {
  const GEOSCoordSequence* s = GEOSGeom_getCoordSeq_r(geos(), ring);
  unsigned n = 0;
  GEOSCoordSeq_getSize_r(geos(), s, &n);
  std::vector<PlanPoint> out;
  for (unsigned i = 0; i + 1 < n; ++i) {  // not closed
    double x = 0, y = 0;
    GEOSCoordSeq_getXY_r(geos(), s, i, &x, &y);
    out.push_back({x, y});
  }
  if ((signed_area(out) > 0) != ccw) std::reverse(out.begin(), out.end());
  return out;
}

PlanPolygon plan_polygon(const GEOSGeometry* poly) {
  PlanPolygon p;
  p.outer = ring_points(GEOSGetExteriorRing_r(geos(), poly), true);
  const int holes = GEOSGetNumInteriorRings_r(geos(), poly);
  for (int h = 0; h < holes; ++h)
    p.holes.push_back(ring_points(GEOSGetInteriorRingN_r(geos(), poly, h), false));
  return p;
}

}  // namespace

std::vector<PlanPolygon> model_outline(const std::vector<ModelPiece>& pieces, double margin) {
  std::vector<GEOSGeometry*> tris;
  for (const ModelPiece& p : pieces)
    for (size_t t = 0; t + 2 < p.tri.size(); t += 3)
      if (GEOSGeometry* g =
              triangle(&p.xyz[3 * p.tri[t]], &p.xyz[3 * p.tri[t + 1]], &p.xyz[3 * p.tri[t + 2]]))
        tris.push_back(g);
  if (tris.empty()) return {};
  Geom all(
      GEOSGeom_createCollection_r(geos(), GEOS_MULTIPOLYGON, tris.data(), unsigned(tris.size())));
  Geom merged(GEOSUnaryUnionPrec_r(geos(), all.get(), 1e-4));
  if (!merged) return {};
  Geom grown(margin > 0 ? GEOSBufferWithStyle_r(geos(), merged.get(), margin, 2, GEOSBUF_CAP_FLAT,
                                                GEOSBUF_JOIN_MITRE, 2.0)
                        : GEOSGeom_clone_r(geos(), merged.get()));
  if (!grown) return {};
  Geom simple(GEOSTopologyPreserveSimplify_r(geos(), grown.get(), 0.01));
  if (!simple) return {};
  std::vector<PlanPolygon> out;
  const int n = GEOSGetNumGeometries_r(geos(), simple.get());
  for (int i = 0; i < n; ++i) {
    const GEOSGeometry* g = GEOSGetGeometryN_r(geos(), simple.get(), i);
    if (GEOSGeomTypeId_r(geos(), g) == GEOS_POLYGON && !GEOSisEmpty_r(geos(), g))
      out.push_back(plan_polygon(g));
  }
  // Largest first, then by position: the same order whatever order GEOS returned them in.
  std::sort(out.begin(), out.end(), [](const PlanPolygon& a, const PlanPolygon& b) {
    const double x = signed_area(a.outer), y = signed_area(b.outer);
    return x != y ? x > y : a.outer < b.outer;
  });
  return out;
}

}  // namespace r3dm
