#pragma once
// Mesh simplification for the coarser-level copies of inserted models (meshoptimizer: ~300x
// faster than osgUtil::Simplifier on terrain meshes here, see bench/).
#include <cstddef>
#include <cstdint>
#include <vector>

namespace r3dm {

// Simplifies triangles over float positions (3 per vertex) towards `target_triangles` with at
// most `max_error` metres of geometric error (meshoptimizer's estimate); when that does not reach
// the target, a position-only ("sloppy") pass is taken instead only where it is smaller and
// within the same error. The error wins over the target: the result may keep more triangles.
// Never returns more triangles than it was given. Vertices are shared by position.
std::vector<uint32_t> simplify_triangles(const std::vector<float>& xyz,
                                         const std::vector<uint32_t>& indices,
                                         size_t target_triangles, float max_error);

// The representative vertex of each position (the first with it): a position-welding remap.
std::vector<uint32_t> weld_positions(const std::vector<float>& xyz);

}  // namespace r3dm
