#pragma once
// The mesh the kernels edit (world coordinates, per-vertex texture coordinates) and an edit's
// boundary as segments: what insert_boundaries (boundary_pass.h) makes the TIN follow.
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

// How far outside a footprint without blend its edge's second ring lies: the footprint's height
// drops to the ground within this width (a wall), and the triangles beyond keep the ground.
inline constexpr double kWallWidth = 0.01;

// The curves an edit's edge follows: its rings, and for blend >= 0 the outer edge of the blend
// band (each edge moved out by max(blend, kWallWidth), with arcs of `arc_step` radians around
// convex corners). Without that second ring, a triangle outside the footprint would slope from
// the footprint's new height to its far corners (metres, where the TIN is coarse), moving
// ground the edit must not touch. blend < 0: the rings alone. Where the TIN is dense enough,
// thinning removes the outer edge's vertices again (thin_within).
std::vector<std::array<std::array<double, 2>, 2>> boundary_segments(
    const std::vector<std::vector<std::array<double, 2>>>& rings, double blend,
    double arc_step = 0.3);

// How far beyond its footprint boundary_segments(rings, blend) reaches (the corner arcs' chords
// lie a little outside the band): the plan gives the edit every tile within this distance, so
// that both tiles at a border see the segments that cross it (or one would split its border
// edge alone: a crack).
double boundary_reach(double blend, double arc_step = 0.3);

}  // namespace r3dm
