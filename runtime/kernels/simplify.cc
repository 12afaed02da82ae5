#include "runtime/kernels/simplify.h"

#include <meshoptimizer.h>

#include <algorithm>
#include <cmath>

namespace r3dm {

std::vector<uint32_t> weld_positions(const std::vector<float>& xyz) {
  const size_t n = xyz.size() / 3;
  std::vector<uint32_t> remap(n);
  if (n == 0) return remap;
  const size_t unique =
      meshopt_generateVertexRemap(remap.data(), nullptr, n, xyz.data(), n, 3 * sizeof(float));
  // remap[i] is the new index; turn it into "first original vertex with that position".
  std::vector<uint32_t> first(unique, UINT32_MAX);
  for (size_t i = 0; i < n; ++i)
    if (first[remap[i]] == UINT32_MAX) first[remap[i]] = uint32_t(i);
  for (size_t i = 0; i < n; ++i) remap[i] = first[remap[i]];
  return remap;
}

std::vector<uint32_t> simplify_triangles(const std::vector<float>& xyz,
                                         const std::vector<uint32_t>& indices,
                                         size_t target_triangles, float max_error) {
  if (indices.size() / 3 <= target_triangles || indices.empty()) return indices;
  const std::vector<uint32_t> weld = weld_positions(xyz);
  std::vector<uint32_t> welded(indices.size());
  for (size_t i = 0; i < indices.size(); ++i) welded[i] = weld[indices[i]];
  // meshopt errors are relative to the mesh extent.
  float lo[3] = {1e30f, 1e30f, 1e30f}, hi[3] = {-1e30f, -1e30f, -1e30f};
  for (size_t v = 0; v < xyz.size() / 3; ++v)
    for (int k = 0; k < 3; ++k)
      lo[k] = std::min(lo[k], xyz[3 * v + size_t(k)]),
      hi[k] = std::max(hi[k], xyz[3 * v + size_t(k)]);
  const float extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 1e-6f});
  const float rel = std::max(max_error / extent, 1e-4f);
  std::vector<uint32_t> out(welded.size());
  size_t n = meshopt_simplify(out.data(), welded.data(), welded.size(), xyz.data(), xyz.size() / 3,
                              3 * sizeof(float), target_triangles * 3, rel, 0, nullptr);
  if (n / 3 > target_triangles) {
    // Short of the target within the error: a position-only pass may get closer, but only
    // within the same error (unbounded, it dropped 67 m of a tower's top on a coarse level).
    std::vector<uint32_t> sloppy(welded.size());
    float err = 0;
    const size_t m =
        meshopt_simplifySloppy(sloppy.data(), welded.data(), welded.size(), xyz.data(),
                               xyz.size() / 3, 3 * sizeof(float), target_triangles * 3, rel, &err);
    if (m < n && m > 0 && err <= rel) out.swap(sloppy), n = m;
  }
  out.resize(n);
  if (out.size() > indices.size()) return indices;
  return out;
}

}  // namespace r3dm
