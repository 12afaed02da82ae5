#pragma once
// Where a TIN crosses a flatten's target plane. A cut (or fill) flatten moves only the ground
// above (below) its target: result = min(z, target) per vertex. A triangle from a vertex it
// moved to one it left then slopes across the line where the ground met the target, so ground
// already below a cut's target sank (up to 1.5 m by trees on real data) and ground above a fill's
// rose. With that line in the TIN first (its segments inserted like an edit's boundary), every
// triangle lies on one side of it, and min(z, target) is exact on the whole surface.
#include <array>
#include <vector>

#include "runtime/kernels/boundary_insert.h"
#include "runtime/kernels/height_ops.h"

namespace r3dm {

// The segments, per triangle of `m`, where its surface crosses z = a x + b y + c (op's target),
// for the triangles with a vertex the operator touches (op.touches). A crossing on an edge is
// computed from the edge's two ends in position order, so that the two tiles of a border edge
// find the same point bit for bit (no crack). Triangles lying on the plane, or touching it at
// one point only, give none.
std::vector<std::array<std::array<double, 2>, 2>> target_contour(const WorldMesh& m,
                                                                 const HeightOp& op);

}  // namespace r3dm
