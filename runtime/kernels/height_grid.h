#pragma once
// HeightGrid: one level's height samples on the global node lattice of the quadtree
// (node (I, J) at origin + (I, J) * spacing). NaN marks nodata.
#include <cmath>
#include <cstdint>
#include <vector>

namespace r3dm {

struct HeightGrid {
  double origin_x = 0, origin_y = 0;  // world position of node (0, 0) of the lattice
  double spacing = 1;
  int64_t i0 = 0, j0 = 0;     // lattice index of the first stored node
  int width = 0, height = 0;  // stored nodes
  std::vector<float> z;

  float at(int64_t I, int64_t J) const {
    return z[size_t(J - j0) * size_t(width) + size_t(I - i0)];
  }
  float& at(int64_t I, int64_t J) { return z[size_t(J - j0) * size_t(width) + size_t(I - i0)]; }
  bool contains(int64_t I, int64_t J) const {
    return I >= i0 && J >= j0 && I < i0 + width && J < j0 + height;
  }
  double x(int64_t I) const { return origin_x + double(I) * spacing; }
  double y(int64_t J) const { return origin_y + double(J) * spacing; }
  // Bilinear height at a world position, clamped to the stored nodes.
  double sample(double x, double y) const;
};

// Replaces every NaN by the mean of its valid 4-neighbours, ring by ring outwards from the
// data (deterministic, order-independent). Returns false if the grid holds no valid sample.
bool fill_nodata(HeightGrid& g);

// The next coarser level over nodes [ci0, ci0+cw) x [cj0, cj0+ch): node (I, J) takes the
// 3x3 binomial-filtered fine value at (2I, 2J); fine nodes missing from `fine` are NaN.
HeightGrid downsample(const HeightGrid& fine, int64_t ci0, int64_t cj0, int cw, int ch);

}  // namespace r3dm
