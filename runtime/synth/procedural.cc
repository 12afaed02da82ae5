// The procedural demo terrain. Feature positions are fixed (example manifests in edits/ refer
// to them); the seed only changes the small-scale noise and the jitter of repeated blocks.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "runtime/synth/height_source.h"

namespace r3dm {

namespace {

uint64_t mix(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}
double hash01(uint64_t seed, int64_t a, int64_t b) {
  return double(mix(seed ^ mix(uint64_t(a) * 0x632be59bd9b4e019ull ^ mix(uint64_t(b)))) >> 11) *
         0x1.0p-53;
}
double smooth(double t) { return t * t * (3 - 2 * t); }
double value_noise(uint64_t seed, double x, double y) {
  const double fx = std::floor(x), fy = std::floor(y);
  const int64_t ix = int64_t(fx), iy = int64_t(fy);
  const double tx = smooth(x - fx), ty = smooth(y - fy);
  const double a = hash01(seed, ix, iy), b = hash01(seed, ix + 1, iy);
  const double c = hash01(seed, ix, iy + 1), d = hash01(seed, ix + 1, iy + 1);
  return (a + (b - a) * tx) * (1 - ty) + (c + (d - c) * tx) * ty - 0.5;
}

struct Hill {
  double x, y, h, sigma;
};
struct Blob {
  double x, y, w, l, angle, h;
};  // a badly reconstructed building
struct Spike {
  double x, y, r, amp;
};  // a noisy distorted landmark

// Positions in metres from the south-west corner of a 1024 m block.
constexpr Hill kHills[] = {{220, 760, 28, 90},
                           {780, 820, 18, 120},
                           {600, 330, 34, 70},
                           {880, 220, 12, 140},
                           {140, 300, 9, 60}};
constexpr Blob kBlobs[] = {{430, 610, 24, 36, 0.3, 12}, {470, 660, 18, 18, 0.3, 9},
                           {520, 585, 30, 16, 0.3, 15}, {300, 180, 40, 22, -0.2, 8},
                           {700, 610, 20, 20, 0.0, 18}, {740, 560, 16, 28, 0.8, 7},
                           {360, 880, 26, 26, 0.5, 10}, {930, 640, 22, 34, -0.6, 11}};
constexpr Spike kSpikes[] = {{610, 470, 18, 6}, {250, 520, 12, 4}, {850, 420, 15, 5}};

class Procedural final : public HeightSource {
 public:
  Procedural(std::array<double, 4> extent, uint64_t seed) : extent_(extent), seed_(seed) {}

  std::optional<double> height(double x, double y) const override {
    if (x < extent_[0] || y < extent_[1] || x > extent_[2] || y > extent_[3]) return std::nullopt;
    Parts p = parts(x, y);
    return p.ground + p.building;
  }
  std::array<double, 4> extent() const override { return extent_; }
  double resolution() const override { return 1.0; }
  std::string hcs() const override { return "EPSG:3006"; }
  std::string vcs() const override { return "EPSG:5613"; }
  bool albedo(double x, double y, std::array<double, 3>& c) const override {
    Parts p = parts(x, y);
    if (p.building > 1.0) {
      const double g = 0.55 + 0.1 * value_noise(seed_ + 7, x / 3, y / 3);
      c = {g, g * 0.95, g * 0.9};
      return true;
    }
    if (p.stream > 0.6) {
      c = {0.25, 0.38, 0.55};
      return true;
    }
    return false;
  }

 private:
  struct Parts {
    double ground, building, stream;
  };

  Parts parts(double x, double y) const {
    const double ox = kDemoExtent[0], oy = kDemoExtent[1];
    Parts p{0, 0, 0};
    // Regional slope and large-scale undulation.
    p.ground = 62 + 0.006 * (x - ox) - 0.004 * (y - oy) +
               6 * value_noise(seed_, (x - ox) / 400, (y - oy) / 400);
    const int64_t bx0 = int64_t(std::floor((x - ox) / 1024)),
                  by0 = int64_t(std::floor((y - oy) / 1024));
    for (int64_t by = by0 - 1; by <= by0 + 1; ++by)
      for (int64_t bx = bx0 - 1; bx <= bx0 + 1; ++bx) add_block(p, x, y, bx, by);
    // A stream valley running west-east through every block.
    const double u = x - ox, v = y - oy;
    const double vmod = v - 1024 * std::floor(v / 1024);
    const double centre = 470 + 70 * std::sin(u / 160.0);
    const double d = (vmod - centre) / 28.0;
    const double valley = std::exp(-d * d);
    p.ground -= 11 * valley;
    p.stream = valley;
    // Small-scale roughness (photogrammetric noise).
    p.ground +=
        0.35 * value_noise(seed_ + 1, u / 7, v / 7) + 0.15 * value_noise(seed_ + 2, u / 2, v / 2);
    return p;
  }

  void add_block(Parts& p, double x, double y, int64_t bx, int64_t by) const {
    const bool home = bx == 0 && by == 0;
    const double jx = home ? 0 : (hash01(seed_, bx, by) - 0.5) * 300;
    const double jy = home ? 0 : (hash01(seed_ + 3, bx, by) - 0.5) * 300;
    const double u = x - kDemoExtent[0] - 1024.0 * double(bx) - jx;
    const double v = y - kDemoExtent[1] - 1024.0 * double(by) - jy;
    if (u < -600 || v < -600 || u > 1624 || v > 1624) return;
    for (const Hill& h : kHills) {
      const double dx = u - h.x, dy = v - h.y;
      p.ground += h.h * std::exp(-(dx * dx + dy * dy) / (2 * h.sigma * h.sigma));
    }
    for (const Blob& b : kBlobs) {
      const double ca = std::cos(b.angle), sa = std::sin(b.angle);
      const double du = u - b.x, dv = v - b.y;
      const double a = std::fabs(ca * du + sa * dv) - b.w / 2,
                   c = std::fabs(-sa * du + ca * dv) - b.l / 2;
      const double outside = std::max(a, c);  // < 0 inside the rectangle
      if (outside > 6) continue;
      // Soft walls, a lumpy roof: how photogrammetry renders a building it did not resolve.
      const double wall = 1 - smooth(std::clamp((outside + 3) / 6, 0.0, 1.0));
      const double roof = 1 + 0.12 * value_noise(seed_ + 5, u / 4, v / 4);
      p.building = std::max(p.building, b.h * wall * roof);
    }
    for (const Spike& s : kSpikes) {
      const double dx = u - s.x, dy = v - s.y, r2 = (dx * dx + dy * dy) / (s.r * s.r);
      if (r2 >= 1) continue;
      p.building = std::max(p.building, s.amp * (1 - r2) *
                                            (0.5 + hash01(seed_ + 9, int64_t(std::floor(u / 1.5)),
                                                          int64_t(std::floor(v / 1.5)))));
    }
  }

  std::array<double, 4> extent_;
  uint64_t seed_;
};

}  // namespace

std::unique_ptr<HeightSource> make_procedural_source(std::array<double, 4> extent, uint64_t seed) {
  return std::make_unique<Procedural>(extent, seed);
}

}  // namespace r3dm
