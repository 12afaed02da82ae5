#pragma once
// Re-simplification of the part of a tile that edits changed (issue 13): a flattened or blended
// region needs far fewer triangles than the boundary insertion left there.
#include <cstdint>
#include <vector>

#include "runtime/kernels/boundary_insert.h"

namespace r3dm {

// Simplifies each zone of m (zone[t] for triangle t; 0: keep as it is) on its own with
// meshoptimizer, within max_error metres. Contract:
//  - triangles of zone 0 are kept as they are; vertices are never moved or removed (some may
//    end up used by no triangle), so every vertex keeps its index and values;
//  - a zone's outline (its border with other zones, with zone 0 and the mesh boundary, i.e. the
//    tile border) is locked (meshopt_SimplifyLockBorder): neighbouring tiles stay crack-free and
//    the edges between zones (a footprint's ring between its inside and its blend band) stay;
//  - the surface moves by at most about max_error (meshoptimizer's error, on the zone's own
//    surface); a zone whose result would fold a triangle (clockwise in plan view) is kept as it
//    was; zero-area triangles on collinear outline vertices may remain (no T-junctions);
//  - deterministic. Returns the number of triangles removed.
size_t simplify_zones(WorldMesh& m, const std::vector<uint32_t>& zone, double max_error);

}  // namespace r3dm
