#pragma once
// All of a tile's edit boundaries inserted into its TIN in one pass (issue 13): footprint rings,
// blend-band edges and clear footprints of every edit that touches the tile, given as one list of
// segments. Replaces the former scan of every triangle per segment (insert_segment) by walks
// through the triangle adjacency, so the cost is O(T log T + crossings) for T triangles, not O(T x
// S).
#include <algorithm>
#include <array>
#include <cstddef>
#include <vector>

#include "runtime/kernels/boundary_insert.h"

namespace r3dm {

using Segment2 = std::array<std::array<double, 2>, 2>;

// Points closer than this (metres) are one point: a segment end near a vertex reuses it, a
// crossing near a vertex passes through it. It keeps new vertices at least this far apart, well
// above the float precision of tile-local coordinates (about 4e-6 m at 32 m from the anchor).
inline constexpr double kBoundarySnap = 1e-4;

struct BoundaryPassStats {
  size_t segments = 0;        // segments that reach the mesh's bounding square
  size_t border_splits = 0;   // new vertices on border edges
  size_t vertices_added = 0;  // all new vertices
  size_t walk_failures = 0;   // pieces abandoned because the predicates disagreed (should be 0)
};

// The band along a square's (a tile's) border that no new vertex but a border vertex goes in:
// max(2 kBoundarySnap, 3e-6 x the square's side) (inspect --check takes vertices within 1e-6 x
// the side of a border for border vertices).
inline double border_band(const std::array<double, 4>& sq) {
  return std::max(2 * kBoundarySnap, 3e-6 * std::max(sq[2] - sq[0], sq[3] - sq[1]));
}
// Whether p lies strictly inside the square less a band of `band` (false for NaN): where a new
// vertex that is not a border vertex may go.
inline bool clear_of_border(const std::array<double, 2>& p, const std::array<double, 4>& sq,
                            double band) {
  return p[0] > sq[0] + band && p[0] < sq[2] - band && p[1] > sq[1] + band && p[1] < sq[3] - band;
}

// Inserts the segments into m, a triangulation of an axis-aligned square (a tile) whose
// boundary edges are the edges without a neighbour. With band = border_band(square). Contract:
//  - afterwards every segment's part inside the square less the band runs along mesh edges,
//    within kBoundarySnap: its ends there are vertices, every crossing with a mesh edge is a
//    vertex (of both triangles), crossing segments meet at one shared vertex, coincident or
//    touching segments share their vertices and edges;
//  - a segment's parts within the band are represented by the vertices where it crosses the
//    border alone, so the edit's edge is followed within the band's width there; no new vertex
//    lies closer to the outline than band - kBoundarySnap (snapping moves points by less than
//    kBoundarySnap) but on it;
//  - border edges are split first, all at once, at points that depend only on the edge's two
//    vertices (in lexicographic order) and the segments that cross it properly (an end on the
//    border makes no vertex there, as the neighbour may not have that edit; exact orientation
//    signs, each segment in lexicographic order; crossings within kBoundarySnap of each other are
//    one): two tiles that share a border edge and get the same segments near it make bit-identical
//    vertices on it, so neighbours stay crack-free; border edges are never split later;
//  - existing vertices keep their index and values (bit for bit); new vertices are appended, z,
//    u and v interpolated linearly in the edge or triangle they split; triangles stay
//    counter-clockwise; no vertex lies inside an edge (no T-junctions);
//  - the result depends only on m and the segment list (order included): deterministic;
//  - cost: O(T log T) to index the mesh, then each segment is walked through the triangles it
//    crosses; border edges find their segments in a bucket grid.
BoundaryPassStats insert_boundaries(WorldMesh& m, const std::vector<Segment2>& segments);

}  // namespace r3dm
