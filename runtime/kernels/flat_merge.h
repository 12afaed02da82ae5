#pragma once
// Lossless thinning of a TIN after edits (issue 13): a flattened footprint is one plane, but the
// boundary insertion and the source's own detail leave hundreds of vertices on it. A vertex whose
// whole neighbourhood lies on one plane in height and in texture coordinates adds nothing to the
// surface, so it is removed and its hole triangulated again from its neighbours. The surface and
// the texture mapping stay the same (within `tol`), which is what keeps two builds comparable:
// a review diff of two builds sees no cut or fill from the thinning, unlike a lossy
// simplification whose error would depend on the rest of the tile.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "runtime/kernels/boundary_insert.h"

namespace r3dm {

struct FlatMergeStats {
  size_t removed = 0;  // vertices removed
};

// Removes every candidate vertex (candidate[v] != 0) that
//  - is interior: its triangles form a closed fan (a vertex on the mesh's outline, e.g. a tile
//    border, is never removed, so neighbouring tiles keep matching vertices);
//  - can go without moving the surface by more than `tol` metres, summed over all removals
//    (in practice: it lies with all its neighbours on one affine function of (x, y) in z, and
//    in u and v within `uv_tol`);
//  - leaves a hole that ear clipping fills with triangles of height >= `min_height` metres each
//    (so that float storage cannot flip them) and with no neighbour on a new edge (no
//    T-junctions). Otherwise the vertex stays.
// Candidates are visited in index order, each removal seeing the mesh as the previous ones left
// it: deterministic for a given mesh and mask. Vertices keep their indices and values; removed
// ones become unreferenced and removed[v] is set (m.tri keeps only live triangles, in an order
// that depends only on the input). Triangles stay counter-clockwise.
FlatMergeStats merge_flat(WorldMesh& m, const std::vector<uint8_t>& candidate,
                          std::vector<uint8_t>& removed, double tol = 1e-6, double uv_tol = 1e-5,
                          double min_height = 1e-4);

// Thinning within a vertical error budget: what keeps an edited level no heavier than the source
// (a blend band, or a coarse level whose flattened blobs no longer need the source's vertices).
// tol[v] > 0 makes v a candidate and sets how far the surface around it may move: each triangle
// gets the largest tolerance of its vertices, and a triangle a fill makes gets the smallest of
// the triangles it overlaps, so an exact region (a flattened inside, tol 1e-6) stays exact next
// to a lossy one (its blend band). Contract, as merge_flat's, except:
//  - a removal is accepted when, over every triangle of the star, the bound on its error so far
//    plus the largest vertical difference between the old and the new surface over it (exact:
//    the largest is at v or where a spoke crosses a new edge) stays within its tolerance, and the
//    texture coordinates move by at most uv_tol; the new triangles carry the summed bound, so the
//    surface never moves more than its tolerance from the mesh as given, wherever it is sampled
//    (texture coordinates are checked per removal, not summed);
//  - where the star's tolerances change along a straight line through v (a footprint's edge), the
//    hole is first filled on each side of that line separately, keeping the edge.
// `tri_tol`, where given (one per triangle of m.tri), raises a triangle's tolerance above its
// vertices' largest: a triangle whose region the caller knows may move (a blend band's, between
// two edges that are both kept exactly) though none of its corners may.
// merge_flat(m, candidate, ...) is thin_within with tol[v] = candidate[v] ? tol : 0.
FlatMergeStats thin_within(WorldMesh& m, const std::vector<double>& tol,
                           std::vector<uint8_t>& removed, double uv_tol = 1e-5,
                           double min_height = 1e-4, const std::vector<double>* tri_tol = nullptr);

}  // namespace r3dm
