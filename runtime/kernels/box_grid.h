#pragma once
// Boxes bucketed in a uniform grid over a square: which of many boxes (segments', edits') may
// meet a query box, without a pass over all of them. A tile's boundary pass asks it for the
// segments near each border edge (boundary_pass.cc), a coarse tile for the edits near each edge
// (coarse_tile.cc: a root tile holds the whole city's).
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace r3dm {

class BoxGrid {
 public:
  using Box = std::array<double, 4>;  // xmin ymin xmax ymax
  // About `cells` cells a side over `square` (one cell for an empty or unbounded square); a box
  // reaching beyond it goes into the cells at its edge, so every box is found by any query that
  // meets it.
  BoxGrid(const std::vector<Box>& boxes, const Box& square, int cells = 32);
  // Into `out`: the index of every box that meets b, and of some that only share a cell with
  // it (callers test the boxes themselves), each once, in increasing order.
  void query(const Box& b, std::vector<uint32_t>& out) const;

 private:
  int index(double w, double origin, int n) const;
  template <class F>
  void for_cells(const Box& b, F f) const {
    for (int j = index(b[1], sq_[1], ny_); j <= index(b[3], sq_[1], ny_); ++j)
      for (int i = index(b[0], sq_[0], nx_); i <= index(b[2], sq_[0], nx_); ++i)
        f(size_t(j) * size_t(nx_) + size_t(i));
  }
  Box sq_;
  double cell_ = 1;
  int nx_ = 1, ny_ = 1;
  std::vector<std::vector<uint32_t>> cells_;
};

}  // namespace r3dm
