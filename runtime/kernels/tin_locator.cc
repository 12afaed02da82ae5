#include "runtime/kernels/tin_locator.h"

#include <algorithm>
#include <cmath>

namespace r3dm {

TinLocator::TinLocator(const std::vector<double>& xyz, const std::vector<uint32_t>& indices)
    : xyz_(xyz), idx_(indices) {
  const size_t nt = indices.size() / 3;
  if (nt == 0) return;
  double x1 = -1e300, y1 = -1e300;
  x0_ = y0_ = 1e300;
  for (size_t v = 0; v < xyz.size() / 3; ++v) {
    x0_ = std::min(x0_, xyz[3 * v]), x1 = std::max(x1, xyz[3 * v]);
    y0_ = std::min(y0_, xyz[3 * v + 1]), y1 = std::max(y1, xyz[3 * v + 1]);
  }
  // About two triangles per cell.
  const double area = std::max((x1 - x0_) * (y1 - y0_), 1e-12);
  cell_ = std::max(std::sqrt(2.0 * area / double(nt)), 1e-9);
  nx_ = std::max(1, int(std::ceil((x1 - x0_) / cell_)) + 1);
  ny_ = std::max(1, int(std::ceil((y1 - y0_) / cell_)) + 1);
  std::vector<uint32_t> count(size_t(nx_) * size_t(ny_) + 1, 0);
  auto range = [&](size_t t, int& ia, int& ib, int& ja, int& jb) {
    double a = 1e300, b = -1e300, c = 1e300, d = -1e300;
    for (int k = 0; k < 3; ++k) {
      const size_t v = indices[3 * t + size_t(k)];
      a = std::min(a, xyz[3 * v]), b = std::max(b, xyz[3 * v]);
      c = std::min(c, xyz[3 * v + 1]), d = std::max(d, xyz[3 * v + 1]);
    }
    ia = std::clamp(int((a - x0_) / cell_), 0, nx_ - 1),
    ib = std::clamp(int((b - x0_) / cell_), 0, nx_ - 1);
    ja = std::clamp(int((c - y0_) / cell_), 0, ny_ - 1),
    jb = std::clamp(int((d - y0_) / cell_), 0, ny_ - 1);
  };
  for (size_t t = 0; t < nt; ++t) {
    int ia, ib, ja, jb;
    range(t, ia, ib, ja, jb);
    for (int j = ja; j <= jb; ++j)
      for (int i = ia; i <= ib; ++i) ++count[size_t(j) * size_t(nx_) + size_t(i) + 1];
  }
  for (size_t c = 1; c < count.size(); ++c) count[c] += count[c - 1];
  start_ = count;
  items_.resize(count.back());
  for (size_t t = 0; t < nt; ++t) {
    int ia, ib, ja, jb;
    range(t, ia, ib, ja, jb);
    for (int j = ja; j <= jb; ++j)
      for (int i = ia; i <= ib; ++i)
        items_[count[size_t(j) * size_t(nx_) + size_t(i)]++] = uint32_t(t);
  }
}

int64_t TinLocator::locate(double x, double y) const {
  if (start_.empty()) return -1;
  const int i = int(std::floor((x - x0_) / cell_)), j = int(std::floor((y - y0_) / cell_));
  if (i < 0 || j < 0 || i >= nx_ || j >= ny_) return -1;
  const size_t c = size_t(j) * size_t(nx_) + size_t(i);
  const double eps = 1e-9 * cell_;
  for (uint32_t k = start_[c]; k < start_[c + 1]; ++k) {
    const size_t t = items_[k];
    const double* a = &xyz_[3 * idx_[3 * t]];
    const double* b = &xyz_[3 * idx_[3 * t + 1]];
    const double* d = &xyz_[3 * idx_[3 * t + 2]];
    const double area = (b[0] - a[0]) * (d[1] - a[1]) - (b[1] - a[1]) * (d[0] - a[0]);
    if (area == 0) continue;
    const double s = area > 0 ? 1.0 : -1.0;
    const double w0 = s * ((b[0] - x) * (d[1] - y) - (b[1] - y) * (d[0] - x));
    const double w1 = s * ((d[0] - x) * (a[1] - y) - (d[1] - y) * (a[0] - x));
    const double w2 = s * ((a[0] - x) * (b[1] - y) - (a[1] - y) * (b[0] - x));
    if (w0 >= -eps * std::fabs(area) && w1 >= -eps * std::fabs(area) &&
        w2 >= -eps * std::fabs(area))
      return int64_t(t);
  }
  return -1;
}

std::optional<double> TinLocator::height(double x, double y) const {
  const int64_t t = locate(x, y);
  if (t < 0) return std::nullopt;
  const double* a = &xyz_[3 * idx_[3 * size_t(t)]];
  const double* b = &xyz_[3 * idx_[3 * size_t(t) + 1]];
  const double* d = &xyz_[3 * idx_[3 * size_t(t) + 2]];
  const double area = (b[0] - a[0]) * (d[1] - a[1]) - (b[1] - a[1]) * (d[0] - a[0]);
  const double w0 = ((b[0] - x) * (d[1] - y) - (b[1] - y) * (d[0] - x)) / area;
  const double w1 = ((d[0] - x) * (a[1] - y) - (d[1] - y) * (a[0] - x)) / area;
  const double w2 = 1 - w0 - w1;
  return w0 * a[2] + w1 * b[2] + w2 * d[2];
}

std::vector<double> MeshSurface::xyz_of(const WorldMesh& m) {
  std::vector<double> xyz;
  xyz.reserve(3 * m.size());
  for (size_t v = 0; v < m.size(); ++v) xyz.insert(xyz.end(), {m.x[v], m.y[v], m.z[v]});
  return xyz;
}

MeshSurface::MeshSurface(const WorldMesh& m) : xyz_(xyz_of(m)), tri_(m.tri), at_(xyz_, tri_) {}

}  // namespace r3dm
