#include "runtime/kernels/height_grid.h"

#include <algorithm>

namespace r3dm {

double HeightGrid::sample(double px, double py) const {
  const double fx = std::clamp((px - origin_x) / spacing - double(i0), 0.0, double(width - 1));
  const double fy = std::clamp((py - origin_y) / spacing - double(j0), 0.0, double(height - 1));
  const int ix = std::min(int(fx), width - 2 < 0 ? 0 : width - 2);
  const int iy = std::min(int(fy), height - 2 < 0 ? 0 : height - 2);
  const double tx = fx - ix, ty = fy - iy;
  auto v = [&](int a, int b) {
    return double(z[size_t(std::min(iy + b, height - 1)) * size_t(width) +
                    size_t(std::min(ix + a, width - 1))]);
  };
  return (v(0, 0) * (1 - tx) + v(1, 0) * tx) * (1 - ty) + (v(0, 1) * (1 - tx) + v(1, 1) * tx) * ty;
}

bool fill_nodata(HeightGrid& g) {
  const int w = g.width, h = g.height;
  std::vector<size_t> front;
  size_t valid = 0;
  for (size_t k = 0; k < g.z.size(); ++k) valid += !std::isnan(g.z[k]);
  if (valid == 0) return false;
  if (valid == g.z.size()) return true;
  auto is_front = [&](int x, int y) {
    if (!std::isnan(g.z[size_t(y) * w + x])) return false;
    return (x > 0 && !std::isnan(g.z[size_t(y) * w + x - 1])) ||
           (x + 1 < w && !std::isnan(g.z[size_t(y) * w + x + 1])) ||
           (y > 0 && !std::isnan(g.z[size_t(y - 1) * w + x])) ||
           (y + 1 < h && !std::isnan(g.z[size_t(y + 1) * w + x]));
  };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (is_front(x, y)) front.push_back(size_t(y) * w + x);
  std::vector<float> next;
  std::vector<uint8_t> queued(g.z.size(), 0);
  while (!front.empty()) {
    // Compute the whole ring from the previous state, then write it: order-independent.
    next.resize(front.size());
    for (size_t f = 0; f < front.size(); ++f) {
      const int x = int(front[f] % w), y = int(front[f] / w);
      double sum = 0;
      int cnt = 0;
      auto add = [&](int xx, int yy) {
        const float v = g.z[size_t(yy) * w + xx];
        if (!std::isnan(v)) sum += v, ++cnt;
      };
      if (x > 0) add(x - 1, y);
      if (x + 1 < w) add(x + 1, y);
      if (y > 0) add(x, y - 1);
      if (y + 1 < h) add(x, y + 1);
      next[f] = float(sum / cnt);
    }
    for (size_t f = 0; f < front.size(); ++f) g.z[front[f]] = next[f];
    std::vector<size_t> ring;
    for (size_t k : front) {
      const int x = int(k % w), y = int(k / w);
      const int nx[4] = {x - 1, x + 1, x, x}, ny[4] = {y, y, y - 1, y + 1};
      for (int d = 0; d < 4; ++d) {
        if (nx[d] < 0 || ny[d] < 0 || nx[d] >= w || ny[d] >= h) continue;
        const size_t q = size_t(ny[d]) * w + nx[d];
        if (std::isnan(g.z[q]) && !queued[q]) queued[q] = 1, ring.push_back(q);
      }
    }
    std::sort(ring.begin(), ring.end());
    front.swap(ring);
  }
  return true;
}

HeightGrid downsample(const HeightGrid& fine, int64_t ci0, int64_t cj0, int cw, int ch) {
  HeightGrid c;
  c.origin_x = fine.origin_x;
  c.origin_y = fine.origin_y;
  c.spacing = fine.spacing * 2;
  c.i0 = ci0;
  c.j0 = cj0;
  c.width = cw;
  c.height = ch;
  c.z.assign(size_t(cw) * size_t(ch), NAN);
  static const double k[3] = {0.25, 0.5, 0.25};
  for (int y = 0; y < ch; ++y) {
    for (int x = 0; x < cw; ++x) {
      const int64_t I = 2 * (ci0 + x), J = 2 * (cj0 + y);
      if (!fine.contains(I, J)) continue;
      double sum = 0, wsum = 0;
      for (int b = -1; b <= 1; ++b)
        for (int a = -1; a <= 1; ++a) {
          if (!fine.contains(I + a, J + b)) continue;
          const float v = fine.at(I + a, J + b);
          if (std::isnan(v)) continue;
          const double wgt = k[a + 1] * k[b + 1];
          sum += wgt * v, wsum += wgt;
        }
      if (wsum > 0) c.z[size_t(y) * cw + x] = float(sum / wsum);
    }
  }
  return c;
}

}  // namespace r3dm
