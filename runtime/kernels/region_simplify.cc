#include "runtime/kernels/region_simplify.h"

#include <meshoptimizer.h>

#include <algorithm>

namespace r3dm {

namespace {

// Positions as floats relative to the first vertex: meshoptimizer's input, precise to well
// under a millimetre over a tile.
std::vector<float> local_positions(const WorldMesh& m) {
  std::vector<float> xyz(3 * m.size());
  for (size_t v = 0; v < m.size(); ++v) {
    xyz[3 * v] = float(m.x[v] - m.x[0]);
    xyz[3 * v + 1] = float(m.y[v] - m.y[0]);
    xyz[3 * v + 2] = float(m.z[v] - m.z[0]);
  }
  return xyz;
}

// No triangle folded (clockwise in plan view, world coordinates). Zero-area ones may remain:
// with a locked outline that has collinear vertices (a tile border), meshoptimizer can leave a
// triangle on three of them, and dropping it would leave a T-junction.
bool all_ccw(const WorldMesh& m, const std::vector<uint32_t>& tri) {
  for (size_t t = 0; t < tri.size(); t += 3) {
    const uint32_t a = tri[t], b = tri[t + 1], c = tri[t + 2];
    const double o = (m.x[b] - m.x[a]) * (m.y[c] - m.y[a]) - (m.y[b] - m.y[a]) * (m.x[c] - m.x[a]);
    if (!(o > -1e-9)) return false;
  }
  return true;
}

// One zone through meshoptimizer on its own vertices only (a zone is small next to the tile:
// passing the whole vertex array would cost O(vertices) per zone).
std::vector<uint32_t> simplify_one(const std::vector<uint32_t>& in, const std::vector<float>& xyz,
                                   double max_error) {
  std::vector<uint32_t> used(in), local(in.size());
  std::sort(used.begin(), used.end());
  used.erase(std::unique(used.begin(), used.end()), used.end());
  std::vector<float> pos;
  pos.reserve(3 * used.size());
  for (uint32_t v : used) pos.insert(pos.end(), &xyz[3 * size_t(v)], &xyz[3 * size_t(v)] + 3);
  for (size_t i = 0; i < in.size(); ++i)
    local[i] = uint32_t(std::lower_bound(used.begin(), used.end(), in[i]) - used.begin());
  // meshoptimizer's error is relative to the extent of the positions it is given.
  const float scale = meshopt_simplifyScale(pos.data(), used.size(), 3 * sizeof(float));
  if (!(scale > 0)) return in;
  const float rel_error = float(max_error) / scale;
  std::vector<uint32_t> res(in.size());
  res.resize(meshopt_simplify(res.data(), local.data(), local.size(), pos.data(), used.size(),
                              3 * sizeof(float), 0, rel_error, meshopt_SimplifyLockBorder,
                              nullptr));
  for (uint32_t& v : res) v = used[v];
  return res;
}

}  // namespace

size_t simplify_zones(WorldMesh& m, const std::vector<uint32_t>& zone, double max_error) {
  const size_t nt = m.tri.size() / 3;
  if (nt == 0 || zone.size() != nt || max_error <= 0) return 0;
  const std::vector<float> xyz = local_positions(m);
  std::vector<uint32_t> order(nt);  // triangles by zone, in their order within a zone
  for (size_t t = 0; t < nt; ++t) order[t] = uint32_t(t);
  std::stable_sort(order.begin(), order.end(),
                   [&](uint32_t a, uint32_t b) { return zone[a] < zone[b]; });
  std::vector<uint32_t> out;  // zone 0 first, then each zone's result in zone order
  out.reserve(m.tri.size());
  for (size_t i = 0; i < nt;) {
    const uint32_t z = zone[order[i]];
    std::vector<uint32_t> in;
    for (; i < nt && zone[order[i]] == z; ++i)
      in.insert(in.end(), &m.tri[3 * size_t(order[i])], &m.tri[3 * size_t(order[i])] + 3);
    if (z == 0) {
      out.insert(out.end(), in.begin(), in.end());
      continue;
    }
    std::vector<uint32_t> res = simplify_one(in, xyz, max_error);
    const std::vector<uint32_t>& keep = all_ccw(m, res) ? res : in;
    out.insert(out.end(), keep.begin(), keep.end());
  }
  const size_t removed = nt - out.size() / 3;
  m.tri.swap(out);
  return removed;
}

}  // namespace r3dm
