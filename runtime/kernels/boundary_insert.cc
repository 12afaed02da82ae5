#include "runtime/kernels/boundary_insert.h"

namespace r3dm {

uint32_t WorldMesh::add(double px, double py, double pz, float pu, float pv) {
  x.push_back(px), y.push_back(py), z.push_back(pz), u.push_back(pu), v.push_back(pv);
  return uint32_t(x.size() - 1);
}

std::vector<std::array<std::array<double, 2>, 2>> boundary_segments(
    const std::vector<std::vector<std::array<double, 2>>>& rings) {
  std::vector<std::array<std::array<double, 2>, 2>> segs;
  for (const auto& r : rings)
    for (size_t i = 0; i < r.size(); ++i) segs.push_back({r[i], r[(i + 1) % r.size()]});
  return segs;
}

}  // namespace r3dm
