#include "runtime/synth/buildings.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "runtime/dataset.h"

namespace r3dm {

namespace {

// A hash of a lattice point, uniform in [0, 1): deterministic on every platform.
double lattice_hash(int64_t i, int64_t j, uint64_t seed) {
  uint64_t h = seed * 0x9E3779B97F4A7C15ull ^ uint64_t(i) * 0xBF58476D1CE4E5B9ull ^
               uint64_t(j) * 0x94D049BB133111EBull;
  h ^= h >> 31, h *= 0xD6E8FEDA0CDB5A6Full, h ^= h >> 29;
  return double(h >> 11) * 0x1.0p-53;
}

// Bilinear value noise on a 1.5 m lattice: the small bumps of a photogrammetric roof.
double roof_noise(double x, double y, uint64_t seed) {
  const double s = 1.5, fx = x / s, fy = y / s;
  const int64_t i = int64_t(std::floor(fx)), j = int64_t(std::floor(fy));
  const double tx = fx - double(i), ty = fy - double(j);
  const double a = lattice_hash(i, j, seed), b = lattice_hash(i + 1, j, seed);
  const double c = lattice_hash(i, j + 1, seed), d = lattice_hash(i + 1, j + 1, seed);
  return (a + (b - a) * tx) * (1 - ty) + (c + (d - c) * tx) * ty - 0.5;
}

double smoothstep(double t) {
  t = std::clamp(t, 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

class BuildingSource : public HeightSource {
 public:
  BuildingSource(std::unique_ptr<HeightSource> base, std::vector<BuildingBlob> blobs, uint64_t seed)
      : base_(std::move(base)), blobs_(std::move(blobs)), seed_(seed) {
    const auto e = base_->extent();
    x0_ = e[0], y0_ = e[1];
    nx_ = std::max(1, int(std::ceil((e[2] - e[0]) / kCell)));
    ny_ = std::max(1, int(std::ceil((e[3] - e[1]) / kCell)));
    cells_.resize(size_t(nx_) * size_t(ny_));
    for (size_t b = 0; b < blobs_.size(); ++b) {
      const BuildingBlob& k = blobs_[b];
      const double r = std::hypot(k.half_w, k.half_d) + kSoftWall;
      const int i0 = cell(k.centre[0] - r - x0_, nx_), i1 = cell(k.centre[0] + r - x0_, nx_);
      const int j0 = cell(k.centre[1] - r - y0_, ny_), j1 = cell(k.centre[1] + r - y0_, ny_);
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) cells_[size_t(j) * size_t(nx_) + size_t(i)].push_back(b);
    }
  }

  std::optional<double> height(double x, double y) const override {
    const std::optional<double> ground = base_->height(x, y);
    if (!ground) return ground;
    const auto& list =
        cells_[size_t(cell(y - y0_, ny_)) * size_t(nx_) + size_t(cell(x - x0_, nx_))];
    double raise = 0;
    for (size_t b : list) raise = std::max(raise, blob_height(blobs_[b], b, x, y));
    return *ground + raise;
  }
  std::array<double, 4> extent() const override { return base_->extent(); }
  double resolution() const override { return base_->resolution(); }
  std::string hcs() const override { return base_->hcs(); }
  std::string vcs() const override { return base_->vcs(); }
  double unit_to_metre() const override { return base_->unit_to_metre(); }
  std::string unit_name() const override { return base_->unit_name(); }
  std::string source_crs() const override { return base_->source_crs(); }
  bool albedo(double x, double y, std::array<double, 3>& rgb) const override {
    return base_->albedo(x, y, rgb);
  }

 private:
  static constexpr double kCell = 16.0;
  static int cell(double d, int n) { return std::clamp(int(std::floor(d / kCell)), 0, n - 1); }

  // The blob's height above the ground at (x, y): a gabled, noisy roof behind a soft wall.
  double blob_height(const BuildingBlob& k, size_t b, double x, double y) const {
    const double c = std::cos(k.angle), s = std::sin(k.angle);
    const double dx = x - k.centre[0], dy = y - k.centre[1];
    const double u = c * dx + s * dy, v = -s * dx + c * dy;
    const double qx = std::fabs(u) - k.half_w, qy = std::fabs(v) - k.half_d;
    const double sd = std::hypot(std::max(qx, 0.0), std::max(qy, 0.0)) +
                      std::min(std::max(qx, qy), 0.0);  // signed distance to the box
    if (sd >= kSoftWall) return 0;
    const double wall = smoothstep((kSoftWall - sd) / (2 * kSoftWall));
    const double ridge = 0.15 * k.half_d * (1 - std::min(1.0, std::fabs(v) / k.half_d));
    return wall * (k.height + ridge + 0.3 * roof_noise(x, y, seed_ + b));
  }

  std::unique_ptr<HeightSource> base_;
  std::vector<BuildingBlob> blobs_;
  uint64_t seed_;
  double x0_ = 0, y0_ = 0;
  int nx_ = 1, ny_ = 1;
  std::vector<std::vector<size_t>> cells_;
};

}  // namespace

std::vector<std::array<double, 2>> BuildingBlob::footprint() const {
  const double c = std::cos(angle), s = std::sin(angle);
  const double w = half_w + kSoftWall, d = half_d + kSoftWall;
  std::vector<std::array<double, 2>> ring;
  for (auto [su, sv] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}})
    ring.push_back({centre[0] + c * su * w - s * sv * d, centre[1] + s * su * w + c * sv * d});
  return ring;
}

std::vector<BuildingBlob> make_buildings(int n, const std::array<double, 4>& extent,
                                         uint64_t seed) {
  std::mt19937_64 rng(seed * 7919 + 13);
  auto uni = [&rng](double a, double b) {
    return a + (b - a) * double(rng() >> 11) * 0x1.0p-53;  // the same on every library
  };
  const double m = 10 + 20;  // 10 m from the edge, plus the largest half diagonal
  std::vector<BuildingBlob> out;
  while (int(out.size()) < n) {
    BuildingBlob k;
    k.half_w = uni(4, 15), k.half_d = uni(4, 10), k.height = uni(5, 25);
    const double mode = uni(0, 1);
    if (!out.empty() && mode < 0.35) {
      // Against the previous blob's wall along its w axis: boxes touching (mode < 0.2), or the
      // footprints (grown by the soft wall) sharing an edge line.
      const BuildingBlob& p = out.back();
      k.angle = p.angle, k.half_d = p.half_d;
      const double gap = p.half_w + k.half_w + (mode < 0.2 ? 0.0 : 2 * kSoftWall);
      k.centre = {p.centre[0] + gap * std::cos(p.angle), p.centre[1] + gap * std::sin(p.angle)};
      if (k.centre[0] < extent[0] + m || k.centre[0] > extent[2] - m ||
          k.centre[1] < extent[1] + m || k.centre[1] > extent[3] - m)
        continue;  // would leave the extent: draw again
    } else {
      k.angle = uni(0, M_PI / 2);
      k.centre = {uni(extent[0] + m, extent[2] - m), uni(extent[1] + m, extent[3] - m)};
    }
    out.push_back(k);
  }
  return out;
}

std::unique_ptr<HeightSource> with_buildings(std::unique_ptr<HeightSource> base,
                                             std::vector<BuildingBlob> blobs, uint64_t seed) {
  return std::make_unique<BuildingSource>(std::move(base), std::move(blobs), seed);
}

std::string buildings_geojson(const std::vector<BuildingBlob>& blobs, const std::string& hcs) {
  std::string s =
      "{\"type\": \"FeatureCollection\",\n\"crs\": {\"type\": \"name\", "
      "\"properties\": {\"name\": \"" +
      hcs + "\"}},\n\"features\": [\n";
  for (size_t i = 0; i < blobs.size(); ++i) {
    s += "{\"type\": \"Feature\", \"id\": " + std::to_string(i) + ", \"properties\": {\"id\": \"b" +
         std::to_string(i) + "\", \"height\": " + format_fixed(blobs[i].height, 2) +
         "}, \"geometry\": {\"type\": \"Polygon\", \"coordinates\": [[";
    auto ring = blobs[i].footprint();
    ring.push_back(ring.front());  // GeoJSON rings are closed
    for (size_t v = 0; v < ring.size(); ++v)
      s += (v ? ", [" : "[") + format_fixed(ring[v][0], 3) + ", " + format_fixed(ring[v][1], 3) +
           "]";
    s += "]]}}";
    s += i + 1 < blobs.size() ? ",\n" : "\n";
  }
  return s + "]}\n";
}

}  // namespace r3dm
