#pragma once
// A ring's edges bucketed by position, so that the two questions a height operator asks of
// every vertex (inside? how far from the edge, up to a reach?) cost the edges near the point,
// not the whole ring (a 1M-vertex footprint made build O(vertices x ring)). The answers are
// those of point_in_ring and a linear scan of seg_dist2, bit for bit: the same edges are tested
// with the same arithmetic in the same argument order, only edges that cannot matter are skipped.
#include <array>
#include <cstdint>
#include <vector>

namespace r3dm {

class RingIndex {
 public:
  using P2 = std::array<double, 2>;
  // Indexes ring `r` (not closed, at least 3 points; it must outlive the index) for distances
  // up to `reach` (> 0).
  RingIndex(const std::vector<P2>& r, double reach);

  // point_in_ring(p, r) (runtime/kernels/geom2.h), exactly.
  bool inside(const P2& p) const;
  // The minimum of seg_dist2(p, r[i], r[i + 1]) over all edges when it is below reach^2 (then
  // exactly the linear scan's value); otherwise some value >= reach^2 (1e300 when no edge is
  // near).
  double dist2(const P2& p) const;

 private:
  const std::vector<P2>& r_;
  // Strips along y for inside(): edge i (from r[i-1] to r[i], point_in_ring's j, i) listed in
  // every strip its y range meets.
  double y0_ = 0, y1_ = 0, strip_h_ = 1;
  int strips_ = 0;
  std::vector<uint32_t> strip_start_, strip_edges_;
  // A grid for dist2(): edge i (r[i] to r[i + 1]) in every cell its box grown by the reach
  // meets.
  double gx0_ = 0, gy0_ = 0, gx1_ = 0, gy1_ = 0, cell_ = 1;
  int nx_ = 0, ny_ = 0;
  std::vector<uint32_t> cell_start_, cell_edges_;
};

}  // namespace r3dm
