#pragma once
// A mesh's vertices bucketed in a uniform grid over their box, so that an operator reaches the
// vertices within its bounds without a pass over all of them: a coarse tile gets hundreds of
// edits (the whole city under a root tile), each applied several times while the level's
// vertices are found (coarse_tile.cc), and that pass was a twentieth of a city build.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "runtime/kernels/boundary_insert.h"

namespace r3dm {

class VertexBuckets {
 public:
  // Buckets of about four vertices each over the positions of m as they are now (the heights
  // may change later; the positions and the count must not, see `count`).
  explicit VertexBuckets(const WorldMesh& m);
  // How many vertices the buckets hold: a mesh of another size is not the one they were made for.
  size_t count() const { return count_; }
  // Calls f(v) once for every vertex v whose position lies within b = {x0, y0, x1, y1}
  // (inclusive), and for some outside it (those of the buckets b overlaps): the caller still
  // tests the position. In no particular order. NaN bounds visit nothing.
  template <class F>
  void visit(const std::array<double, 4>& b, F f) const {
    if (count_ == 0 || !(b[0] <= b[2] && b[1] <= b[3])) return;
    if (all_) {  // (positions with no finite box: every vertex)
      for (size_t v = 0; v < count_; ++v) f(uint32_t(v));
      return;
    }
    const int i0 = cell_of(b[0], x0_, nx_), i1 = cell_of(b[2], x0_, nx_);
    const int j0 = cell_of(b[1], y0_, ny_), j1 = cell_of(b[3], y0_, ny_);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const size_t c = size_t(j) * size_t(nx_) + size_t(i);
        for (uint32_t k = start_[c]; k < start_[c + 1]; ++k) f(items_[k]);
      }
  }

 private:
  int cell_of(double w, double origin, int n) const {
    const double c = std::floor((w - origin) / cell_);  // (NaN: the first cell)
    return c >= double(n - 1) ? n - 1 : c > 0 ? int(c) : 0;
  }
  size_t count_ = 0;
  bool all_ = false;
  double x0_ = 0, y0_ = 0, cell_ = 1;
  int nx_ = 1, ny_ = 1;
  std::vector<uint32_t> start_, items_;  // CSR: the vertices of cell c are items_[start_[c]..]
};

}  // namespace r3dm
