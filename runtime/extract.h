#pragma once
// extract: finest-level tiles merged into one editable file for a modelling tool, in
// world-aligned coordinates around a stated local origin, one group per source transform named
// by its tile (thesis Algorithm 4 keeps these names so that `patch` can split the file back).
#include <array>
#include <filesystem>
#include <vector>

#include "runtime/dataset.h"
#include "runtime/result.h"

namespace r3dm {

struct ExtractResult {
  std::array<double, 3> origin{0, 0, 0};  // world = file coordinates + origin
  size_t tiles = 0, triangles = 0;
};

// Writes `out` (.osgt, .osgb, .flt or .obj, by extension). The origin is a corner of the finest
// grid near the selection's centre (so file coordinates stay small); it is written into the
// root node's descriptions ("origin X Y Z", "tiles ...") where the format keeps them.
Result<ExtractResult> extract(const Dataset& ds, const std::vector<TileKey>& leaves,
                              const std::filesystem::path& out);

}  // namespace r3dm
