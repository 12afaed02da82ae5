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

// The edges of an edit's rings (outer rings and holes alike), each ring closed. Only the
// footprint's own edge is inserted: the blend band's smoothstep weight has zero slope at its
// outer edge, so that edge needs no vertices, and the band is thinned within the level's budget
// afterwards (thin_within, flat_merge.h).
std::vector<std::array<std::array<double, 2>, 2>> boundary_segments(
    const std::vector<std::vector<std::array<double, 2>>>& rings);

}  // namespace r3dm
