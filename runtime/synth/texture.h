#pragma once
// Tile textures: the orthophoto where there is one, otherwise a hillshade over a colour ramp.
#include <cstdint>
#include <vector>

#include "runtime/kernels/height_grid.h"
#include "runtime/synth/height_source.h"
#include "runtime/tile_key.h"

namespace r3dm {

struct TextureInputs {
  const HeightGrid* grid = nullptr;      // the tile's level: shading matches its geometry
  const HeightSource* source = nullptr;  // albedo hints
  const OrthoSource* ortho = nullptr;    // may be null
  double zmin = 0, zmax = 1;             // colour ramp range
};

// size x size RGB texels covering the tile square, row 0 along the tile's south edge.
std::vector<uint8_t> make_texture(const TileGrid& tiles, const TileKey& key, int size,
                                  const TextureInputs& in);

}  // namespace r3dm
