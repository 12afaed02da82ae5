#include "runtime/kernels/box_grid.h"

#include <algorithm>
#include <cmath>

namespace r3dm {

BoxGrid::BoxGrid(const std::vector<Box>& boxes, const Box& square, int cells) : sq_(square) {
  // (max: an empty square, xmin > xmax, or NaN is one of no size.)
  const double w = std::max(0.0, sq_[2] - sq_[0]), h = std::max(0.0, sq_[3] - sq_[1]);
  cell_ = std::max({w / cells, h / cells, 1e-6});
  if (!std::isfinite(cell_)) cell_ = 1e300;  // (a square without a finite size: one cell)
  nx_ = std::isfinite(w) ? int(std::ceil(w / cell_)) + 1 : 1;
  ny_ = std::isfinite(h) ? int(std::ceil(h / cell_)) + 1 : 1;
  cells_.resize(size_t(nx_) * size_t(ny_));
  for (size_t k = 0; k < boxes.size(); ++k)
    for_cells(boxes[k], [&](size_t c) { cells_[c].push_back(uint32_t(k)); });
}

int BoxGrid::index(double w, double origin, int n) const {
  const double c = std::floor((w - origin) / cell_);  // (NaN: the first cell)
  return c >= double(n - 1) ? n - 1 : c > 0 ? int(c) : 0;
}

void BoxGrid::query(const Box& b, std::vector<uint32_t>& out) const {
  out.clear();
  for_cells(b, [&](size_t c) { out.insert(out.end(), cells_[c].begin(), cells_[c].end()); });
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

}  // namespace r3dm
