#pragma once
// Plan-space geometry: footprints (dataset coordinates) against points and tile squares.
#include <vector>

#include "runtime/kernels/geom2.h"
#include "runtime/plan.h"

namespace r3dm {

// Inside the outer ring and outside every hole.
bool in_polygon(const PlanPoint& p, const PlanPolygon& poly);
// (seg_dist2 and point_in_ring: runtime/kernels/geom2.h.)
// Whether the square [x0,x1]x[y0,y1] overlaps the polygons or comes within `blend` of them.
bool square_touches(const std::vector<PlanPolygon>& polys, double x0, double y0, double x1,
                    double y1, double blend);

// The convex hull of points, counter-clockwise, without repeated points.
std::vector<PlanPoint> convex_hull(std::vector<PlanPoint> p);
// A convex counter-clockwise ring grown outwards by `d` (mitred corners); as it is for d <= 0.
std::vector<PlanPoint> grow_convex(const std::vector<PlanPoint>& r, double d);

}  // namespace r3dm
