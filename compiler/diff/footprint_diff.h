#pragma once
// Geometry of a footprint change: areas, vertices added and removed, Hausdorff distance. Pure
// geometry on the normalised polygons of compiler/footprint.h (GEOS for the distance).
#include <vector>

#include "compiler/manifest.h"

namespace r3dm {

struct FootprintMetrics {
  double area_old = 0, area_new = 0;  // outer rings minus holes
  size_t vertices_old = 0, vertices_new = 0;
  size_t vertices_added = 0, vertices_removed = 0;  // multiset difference of the coordinates
  double hausdorff = 0;  // between the outlines (densified, so edges count, not only vertices)
};

// Area of polygons (outer rings minus holes), in square units of their coordinates.
double polygons_area(const std::vector<Polygon>& polygons);

// Compares two footprints given in the same CRS. Either side may be empty (an added or removed
// footprint): then hausdorff is 0 and every vertex is added or removed.
FootprintMetrics compare_footprints(const std::vector<Polygon>& old_polygons,
                                    const std::vector<Polygon>& new_polygons);

}  // namespace r3dm
