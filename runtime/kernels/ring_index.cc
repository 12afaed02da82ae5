#include "runtime/kernels/ring_index.h"

#include <algorithm>
#include <cmath>

#include "runtime/kernels/geom2.h"

namespace r3dm {

namespace {

// Index of v's bucket in [0, n): floor((v - origin) / size), clamped. Monotone in v, so an edge
// whose range holds v is listed in v's bucket.
int bucket(double v, double origin, double size, int n) {
  const double b = std::floor((v - origin) / size);
  return b < 0 ? 0 : b >= n ? n - 1 : int(b);
}

// CSR lists: for each item, the buckets [lo, hi] it is in (a callback gives them).
template <class Range>
void fill(size_t items, size_t buckets, Range range, std::vector<uint32_t>& start,
          std::vector<uint32_t>& list) {
  start.assign(buckets + 1, 0);
  for (size_t i = 0; i < items; ++i) range(i, [&](size_t b) { ++start[b + 1]; });
  for (size_t b = 0; b < buckets; ++b) start[b + 1] += start[b];
  list.resize(start[buckets]);
  std::vector<uint32_t> at(start.begin(), start.end() - 1);
  for (size_t i = 0; i < items; ++i) range(i, [&](size_t b) { list[at[b]++] = uint32_t(i); });
}

}  // namespace

RingIndex::RingIndex(const std::vector<P2>& r, double reach) : r_(r) {
  const size_t n = r.size();
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (const P2& p : r)
    x0 = std::min(x0, p[0]), y0 = std::min(y0, p[1]), x1 = std::max(x1, p[0]),
    y1 = std::max(y1, p[1]);
  // Registrations are bounded: a ring of long edges gets coarser buckets, never n^2 entries.
  const size_t budget = 16 * n + (size_t(1) << 20);

  // Strips.
  y0_ = y0, y1_ = y1;
  for (strips_ = int(std::clamp<size_t>(n / 2, 1, 1 << 16));; strips_ = std::max(1, strips_ / 2)) {
    strip_h_ = y1 > y0 ? (y1 - y0) / strips_ : 1.0;
    size_t total = 0;
    for (size_t i = 0; i < n; ++i) {
      const size_t j = i == 0 ? n - 1 : i - 1;
      total += size_t(bucket(std::max(r[i][1], r[j][1]), y0_, strip_h_, strips_) -
                      bucket(std::min(r[i][1], r[j][1]), y0_, strip_h_, strips_) + 1);
    }
    if (total <= budget || strips_ == 1) break;
  }
  fill(
      n, size_t(strips_),
      [&](size_t i, auto add) {
        const size_t j = i == 0 ? n - 1 : i - 1;
        const int lo = bucket(std::min(r[i][1], r[j][1]), y0_, strip_h_, strips_);
        const int hi = bucket(std::max(r[i][1], r[j][1]), y0_, strip_h_, strips_);
        for (int s = lo; s <= hi; ++s) add(size_t(s));
      },
      strip_start_, strip_edges_);

  // Grid, grown by the reach and a margin for the rounding of seg_dist2.
  const double g = reach * 1.001 + 1e-6;
  gx0_ = x0 - g, gy0_ = y0 - g, gx1_ = x1 + g, gy1_ = y1 + g;
  const double w = x1 - x0 + 2 * g, h = y1 - y0 + 2 * g;
  cell_ = std::max({g, std::sqrt(w * h / double(n)), std::max(w, h) / 2048});
  for (;; cell_ *= 2) {
    nx_ = std::max(1, int(std::ceil(w / cell_))), ny_ = std::max(1, int(std::ceil(h / cell_)));
    size_t total = 0;
    for (size_t i = 0; i < n; ++i) {
      const P2& a = r[i];
      const P2& b = r[(i + 1) % n];
      total += size_t(bucket(std::max(a[0], b[0]) + g, gx0_, cell_, nx_) -
                      bucket(std::min(a[0], b[0]) - g, gx0_, cell_, nx_) + 1) *
               size_t(bucket(std::max(a[1], b[1]) + g, gy0_, cell_, ny_) -
                      bucket(std::min(a[1], b[1]) - g, gy0_, cell_, ny_) + 1);
    }
    if (total <= budget || (nx_ == 1 && ny_ == 1)) break;
  }
  fill(
      n, size_t(nx_) * size_t(ny_),
      [&](size_t i, auto add) {
        const P2& a = r[i];
        const P2& b = r[(i + 1) % n];
        const int cx0 = bucket(std::min(a[0], b[0]) - g, gx0_, cell_, nx_);
        const int cx1 = bucket(std::max(a[0], b[0]) + g, gx0_, cell_, nx_);
        const int cy0 = bucket(std::min(a[1], b[1]) - g, gy0_, cell_, ny_);
        const int cy1 = bucket(std::max(a[1], b[1]) + g, gy0_, cell_, ny_);
        for (int cy = cy0; cy <= cy1; ++cy)
          for (int cx = cx0; cx <= cx1; ++cx) add(size_t(cy) * size_t(nx_) + size_t(cx));
      },
      cell_start_, cell_edges_);
}

bool RingIndex::inside(const P2& p) const {
  // Outside [ymin, ymax) no edge straddles p's y, and point_in_ring toggles nothing (NaN too).
  if (!(p[1] >= y0_ && p[1] < y1_)) return false;
  const size_t n = r_.size();
  const int s = bucket(p[1], y0_, strip_h_, strips_);
  bool in = false;
  for (uint32_t k = strip_start_[size_t(s)]; k < strip_start_[size_t(s) + 1]; ++k) {
    const size_t i = strip_edges_[k], j = i == 0 ? n - 1 : i - 1;
    // point_in_ring's test, with its i and j.
    if ((r_[i][1] > p[1]) != (r_[j][1] > p[1]) &&
        p[0] < (r_[j][0] - r_[i][0]) * (p[1] - r_[i][1]) / (r_[j][1] - r_[i][1]) + r_[i][0])
      in = !in;
  }
  return in;
}

double RingIndex::dist2(const P2& p) const {
  // Beyond the grown box of every edge (or NaN): no edge is within the reach.
  if (!(p[0] >= gx0_ && p[0] <= gx1_ && p[1] >= gy0_ && p[1] <= gy1_)) return 1e300;
  const size_t c =
      size_t(bucket(p[1], gy0_, cell_, ny_)) * size_t(nx_) + size_t(bucket(p[0], gx0_, cell_, nx_));
  const size_t n = r_.size();
  double best = 1e300;
  for (uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
    const size_t i = cell_edges_[k];
    best = std::min(best, seg_dist2(p, r_[i], r_[(i + 1) % n]));
  }
  return best;
}

}  // namespace r3dm
