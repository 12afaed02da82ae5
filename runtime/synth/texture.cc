#include "runtime/synth/texture.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace r3dm {

namespace {

// Low ground green, mid ochre, high grey-white.
std::array<double, 3> ramp(double t) {
  static const double stops[4][3] = {
      {0.36, 0.50, 0.28}, {0.55, 0.60, 0.35}, {0.65, 0.55, 0.40}, {0.85, 0.84, 0.82}};
  t = std::clamp(t, 0.0, 1.0) * 3;
  const int i = std::min(int(t), 2);
  const double f = t - i;
  return {stops[i][0] + (stops[i + 1][0] - stops[i][0]) * f,
          stops[i][1] + (stops[i + 1][1] - stops[i][1]) * f,
          stops[i][2] + (stops[i + 1][2] - stops[i][2]) * f};
}

}  // namespace

std::vector<uint8_t> make_texture(const TileGrid& tiles, const TileKey& key, int size,
                                  const TextureInputs& in) {
  std::vector<uint8_t> rgb(size_t(size) * size_t(size) * 3);
  const double s = tiles.tile_size(key.level), x0 = tiles.min_x(key), y0 = tiles.min_y(key);
  const double texel = s / size, h = in.grid->spacing;
  // Sun from the north-west, 45 degrees up (the cartographic convention).
  const double lx = -0.5, ly = 0.5, lz = std::sqrt(0.5);
  for (int b = 0; b < size; ++b) {
    for (int a = 0; a < size; ++a) {
      const double x = x0 + (a + 0.5) * texel, y = y0 + (b + 0.5) * texel;
      std::array<double, 3> c;
      uint8_t* out = &rgb[(size_t(b) * size_t(size) + size_t(a)) * 3];
      if (in.ortho && in.ortho->sample(x, y, texel, c)) {
        for (int k = 0; k < 3; ++k) out[k] = uint8_t(std::clamp(std::lround(c[k]), 0L, 255L));
        continue;
      }
      const double z = in.grid->sample(x, y);
      const double dzdx = (in.grid->sample(x + h, y) - in.grid->sample(x - h, y)) / (2 * h);
      const double dzdy = (in.grid->sample(x, y + h) - in.grid->sample(x, y - h)) / (2 * h);
      const double nl = std::sqrt(dzdx * dzdx + dzdy * dzdy + 1);
      const double shade = std::max(0.0, (-dzdx * lx - dzdy * ly + lz) / nl);
      if (!in.source || !in.source->albedo(x, y, c))
        c = ramp((z - in.zmin) / std::max(1e-6, in.zmax - in.zmin));
      const double f = 0.35 + 0.75 * shade;
      for (int k = 0; k < 3; ++k)
        out[k] = uint8_t(std::clamp(std::lround(c[k] * f * 255), 0L, 255L));
    }
  }
  return rgb;
}

}  // namespace r3dm
