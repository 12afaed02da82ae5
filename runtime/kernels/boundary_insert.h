#pragma once
// Inserting footprint boundaries into a TIN: triangles that straddle a segment are split where
// their edges cross it, with z and texture coordinates interpolated, so that an edit's edge
// follows its polygon instead of the old triangle edges.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace r3dm {

// A mesh in world coordinates (double) with per-vertex texture coordinates.
struct WorldMesh {
  std::vector<double> x, y, z;
  std::vector<float> u, v;
  std::vector<uint32_t> tri;  // counter-clockwise
  size_t size() const { return x.size(); }
  uint32_t add(double px, double py, double pz, float pu, float pv);
};

// Splits the mesh along segment p-q. Contract:
//  - an edge that the segment crosses properly gets one new vertex at the crossing, computed
//    from the edge's endpoints in a canonical order and the segment in a canonical order, so
//    two tiles that share the edge (a tile border) compute bit-identical vertices: no cracks;
//  - a segment end strictly inside a triangle becomes a vertex; one on an edge splits it;
//  - existing vertices and triangles away from the segment are untouched (indices of the
//    existing vertices do not change; new vertices are appended).
void insert_segment(WorldMesh& m, std::array<double, 2> p, std::array<double, 2> q);

// The curves an edit's edge follows: its rings, and for blend > 0 the outer edge of the blend
// band (each edge moved out by `blend`, with arcs of `arc_step` radians around convex corners).
std::vector<std::array<std::array<double, 2>, 2>> boundary_segments(
    const std::vector<std::vector<std::array<double, 2>>>& rings, double blend,
    double arc_step = 0.3);

}  // namespace r3dm
