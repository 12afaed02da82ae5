#pragma once
// A coarse tile's outline (runtime/exec/coarse_tile.cc): where its border edges are split so that
// the level follows the edits along them, the same in the tile across (no cracks).
#include <array>
#include <cstdint>
#include <vector>

#include "runtime/kernels/boundary_insert.h"
#include "runtime/kernels/box_grid.h"

namespace r3dm::exec {

using P2 = std::array<double, 2>;

// A point on an edge of the mesh's outline: p = a + f (b - a).
struct OutlineExit {
  P2 p;
  uint32_t a, b;
  double f;
};

// The box of the mesh's vertices (xmin ymin xmax ymax).
BoxGrid::Box mesh_box(const WorldMesh& m);

// The half-edges of the mesh's outline (edges of one triangle), half-edge i going from m.tri[i]
// to the next corner of its triangle, in the order of their vertex pairs (min, max).
std::vector<uint32_t> outline_half_edges(const WorldMesh& m);

// Points every `spacing` along each edge of the mesh's outline (an edge of one triangle) that
// an edit's bounds meet, both ends included, as fractions of the edge from its end first in
// position order (an edge's points consecutive): where a border edge may be split for the level
// to follow an edit along it. The tile across computes the same points from the same two
// vertices, and the same edits near them (the edits that reach a border reach both tiles); an
// exit point (coarse_tile.cc) only marks where the edits stop, which leaves an edge that they
// cover end to end but unevenly (a band along a flattened inside) or touch only between its ends
// (a small edit on a long edge) unsplit.
void outline_profile(const WorldMesh& m, const std::vector<std::array<double, 4>>& bounds,
                     double spacing, std::vector<OutlineExit>& out);

// Douglas-Peucker on one edge's profile points lo..hi (outline_profile), z their edited
// heights: into `out`, the points where the edge is split so that the straight line between
// consecutive splits (and the ends) stays within `tol` of every point's height.
void simplify_profile(const std::vector<OutlineExit>& pts, const std::vector<double>& z, size_t lo,
                      size_t hi, double tol, std::vector<P2>& out);

// Splits, point by point, the edge of the mesh's outline that each point lies on (within
// 1e-6 m), z, u and v interpolated along it; nothing for a point on no outline edge, or on more
// than one (at a vertex). Only the outline's half-edges (those without a twin) are looked at:
// an interior edge meets the outline at its vertices only.
void split_outline_edges(WorldMesh& m, const std::vector<P2>& pts);

}  // namespace r3dm::exec
