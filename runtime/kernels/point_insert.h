#pragma once
// What a coarse level takes of an edit's outline (issue 13: each level keeps its own error
// budget). A coarse TIN stands for its level's sample spacing, so an edit's edge is followed
// there only to that spacing: the outline is simplified to the level's tolerance, and its
// corners and edges go in only where the level misses the edit by more than its bound
// (runtime/exec/coarse_tile.cc). An outline smaller than the spacing adds nothing: the level's
// existing vertices only move.
#include <array>
#include <cstddef>
#include <vector>

#include "runtime/kernels/boundary_insert.h"
#include "runtime/kernels/boundary_pass.h"

namespace r3dm {

// Douglas-Peucker on a closed ring (no repeated first point): the vertices that keep every
// dropped one within `tol` of the simplified ring (at least 3 vertices);
// a ring whose bounding box is smaller than `min_extent` on both axes gives nothing.
std::vector<std::array<double, 2>> simplify_ring(const std::vector<std::array<double, 2>>& ring,
                                                 double tol, double min_extent);

// An outline as a coarse level of sample spacing `spacing` takes it: each ring simplified to
// half the spacing (nothing for a ring smaller than the spacing), its corners and its edges.
struct LevelOutline {
  std::vector<std::array<double, 2>> corners;
  std::vector<Segment2> edges;
};
LevelOutline level_outline(const std::vector<std::vector<std::array<double, 2>>>& rings,
                           double spacing);

// Inserts each point strictly inside the square `sq` less a band of `band` metres as a vertex:
// it splits the triangle or the interior edge it lies in (z, u, v interpolated linearly), then
// the edges around it are flipped where the Delaunay criterion asks (TriMesh::legalize), so that
// points inserted close together make a surface of their own instead of slivers to far corners
// (a flipped quad's surface is interpolated again from its same four vertices, moving by at
// most `max_dz`; its texture mapping does not change). A point within kBoundarySnap of a vertex,
// or in the band, is skipped: border edges are never split, so neighbouring tiles keep their
// matching border vertices. Existing vertices keep their index and values; deterministic for a
// given mesh and point list. Returns the number of vertices added.
size_t insert_points(WorldMesh& m, const std::vector<std::array<double, 2>>& points,
                     const std::array<double, 4>& sq, double band, double max_dz = 0);

}  // namespace r3dm
