#pragma once
// snapshot: a top-down picture of one level of a dataset (its TINs rasterized and hillshaded),
// for reviewing edits as before/after images.
#include <array>
#include <filesystem>

#include "runtime/result.h"

namespace r3dm {

struct SnapshotOptions {
  int level = -1;                       // -1: the finest level
  std::array<double, 4> bbox{0, 0, 0, 0};  // xmin ymin xmax ymax; all zero: the whole extent
  double pixel = 0.5;                   // metres per pixel
  double z_exaggeration = 2.0;          // for the hillshade
};

// Writes a PNG (through GDAL) of the level's surface inside bbox.
Status snapshot(const std::filesystem::path& dataset, const SnapshotOptions& o, const std::filesystem::path& png);

}  // namespace r3dm
