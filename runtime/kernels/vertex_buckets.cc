#include "runtime/kernels/vertex_buckets.h"

namespace r3dm {

VertexBuckets::VertexBuckets(const WorldMesh& m) : count_(m.size()) {
  if (count_ == 0) return;
  double x1 = -1e300, y1 = -1e300;
  x0_ = y0_ = 1e300;
  for (size_t v = 0; v < count_; ++v) {
    x0_ = std::min(x0_, m.x[v]), x1 = std::max(x1, m.x[v]);
    y0_ = std::min(y0_, m.y[v]), y1 = std::max(y1, m.y[v]);
  }
  if (!std::isfinite(x1 - x0_) || !std::isfinite(y1 - y0_)) {
    all_ = true;
    return;
  }
  const double area = std::max((x1 - x0_) * (y1 - y0_), 1e-12);
  cell_ = std::max(std::sqrt(4.0 * area / double(count_)), 1e-9);
  // (At most 4096 cells a side, whatever the spread: a vertex far out only makes cells larger.)
  nx_ = int(std::clamp(std::ceil((x1 - x0_) / cell_) + 1, 1.0, 4096.0));
  ny_ = int(std::clamp(std::ceil((y1 - y0_) / cell_) + 1, 1.0, 4096.0));
  cell_ = std::max({cell_, (x1 - x0_) / (nx_ - 0.5), (y1 - y0_) / (ny_ - 0.5)});
  start_.assign(size_t(nx_) * size_t(ny_) + 1, 0);
  std::vector<uint32_t> cell(count_);
  for (size_t v = 0; v < count_; ++v) {
    cell[v] = uint32_t(size_t(cell_of(m.y[v], y0_, ny_)) * size_t(nx_) +
                       size_t(cell_of(m.x[v], x0_, nx_)));
    ++start_[cell[v] + 1];
  }
  for (size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
  items_.resize(count_);
  std::vector<uint32_t> fill(start_.begin(), start_.end() - 1);
  for (size_t v = 0; v < count_; ++v) items_[fill[cell[v]]++] = uint32_t(v);
}

}  // namespace r3dm
