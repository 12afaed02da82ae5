#pragma once
// The rings a footprint is built from, as its readers (footprint.cc, footprint_geojson.cc) hand
// them over: internal to the footprint reader.
#include <string>
#include <vector>

#include "compiler/footprint.h"
#include "compiler/validate_context.h"

namespace r3dm {

// A ring as read, with where each vertex came from.
struct RawRing {
  Ring points;
  std::vector<Loc> locs;  // one per point, or empty: use `where`
  Loc where;
  std::string label;  // "polygon", "hole 2", "WKT polygon 1 ring 2", ...
  bool must_close = false;
  const Loc& at(size_t i) const { return i < locs.size() ? locs[i] : where; }
};

// The polygon of `rings` (first the outer ring, then its holes: checked, cleaned, oriented)
// appended to out.polygons; false after an error (reported). `ordered_rings`: the source says
// which ring is outer (WKT, GeoJSON), so an outer ring inside a hole is a mis-ordering.
bool add_polygon(const std::vector<RawRing>& rings, ValidateContext& ctx, bool geographic,
                 bool ordered_rings, Footprint& out);

}  // namespace r3dm
