#pragma once
// A footprint as the manifest gives it (polygon, WKT or GeoJSON), still in its own CRS: what the
// edit kinds with an area hold. Lengths are in metres.
#include <array>
#include <string>
#include <vector>

#include "compiler/diagnostics.h"

namespace r3dm {

using Point2 = std::array<double, 2>;
using Ring = std::vector<Point2>;  // not closed (no repeated last point)

struct Polygon {
  Ring outer;               // counter-clockwise
  std::vector<Ring> holes;  // clockwise
};

struct Footprint {
  Loc loc;
  std::string crs;  // of the coordinates ("" = the manifest's crs)
  std::vector<Polygon> polygons;
  std::string origin;  // "polygon", "wkt", "geojson:<path>" (for messages)
};

// Where an edit is on the ground, in `crs` ("" = the manifest's): its footprint's outer rings,
// or the point a model stands on. For coverage checks and "outside the dataset" hints.
struct GroundPoints {
  std::string crs;
  std::vector<Point2> points;
};

}  // namespace r3dm
