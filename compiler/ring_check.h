#pragma once
// Ring topology in O(n log n) through GEOS: whether a ring crosses itself and whether two rings
// meet. Footprints of a million vertices check in about a second (bench/ring_bench.cc).
#include <cstddef>
#include <string>

#include "compiler/manifest.h"

namespace r3dm {

// Where a ring crosses or touches itself. Edge i runs from r[i] to r[(i + 1) % n]; `a` < `b`
// are two edges that are not neighbours and meet, when `has_edges`; otherwise only `at` (and
// GEOS's `reason`) say where.
struct RingCrossing {
  bool found = false;
  bool has_edges = false;
  size_t a = 0, b = 0;
  Point2 at{0, 0};
  std::string reason;
};

// The first self-crossing GEOS finds in ring `r` (no closing point, >= 3 distinct points).
RingCrossing ring_crossing(const Ring& r);

// True when an edge of `a` meets an edge of `b` (crossing or touching).
bool rings_meet(const Ring& a, const Ring& b);

// How the area of ring `b` lies against the area of ring `a` (both simple), as OGC validity
// judges holes: kInside when b lies within a, kApart when their areas do not overlap, each
// touching a's edge at most at single points (a hole touching its shell or another hole at a
// point is valid: QGIS and GEOS accept it); kOverlap otherwise (areas overlap, or edges share a
// line).
enum class RingRelation { kInside, kApart, kOverlap };
RingRelation relate_rings(const Ring& a, const Ring& b);

// Whether segments a-b and c-d intersect (touching counts); exact for the inputs' doubles.
bool segments_intersect(const Point2& a, const Point2& b, const Point2& c, const Point2& d);

}  // namespace r3dm
