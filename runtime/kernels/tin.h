#pragma once
// Greedy-insertion TIN (Garland & Heckbert's "fast polygonal approximation of terrains")
// on a regular grid of height samples, with a hard bound on the vertical error.
#include <cstdint>
#include <vector>

namespace r3dm {

struct GridTin {
  // Vertices as grid indices (i along x, j along y) into the (n+1) x (n+1) sample grid.
  std::vector<int32_t> vi, vj;
  // Counter-clockwise triangles (seen from +z), three vertex indices each.
  std::vector<uint32_t> triangles;
};

// Builds a TIN over samples z[j * (n + 1) + i], i, j in 0..n, all finite.
// Contract:
//  - every sample's vertical distance to the TIN is <= tolerance;
//  - the vertices on each tile border are chosen from that border's samples alone (1-D
//    Douglas-Peucker run in increasing i or j), so two tiles that share a border's samples
//    share its vertices exactly: neighbours are crack-free by construction;
//  - the four corners are always vertices; the result depends only on the inputs (exact
//    integer predicates, fixed tie-breaking), so it is deterministic.
GridTin build_grid_tin(const std::vector<float>& z, int n, double tolerance);

}  // namespace r3dm
