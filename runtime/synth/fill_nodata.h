#pragma once
// Nodata filling for synth's height grids with GDAL's GDALFillNodata: inverse-distance
// interpolation from the valid edges in four directions, then smoothing passes, so holes get
// a smooth surface instead of streaks.
#include <cstddef>

#include "runtime/kernels/height_grid.h"
#include "runtime/result.h"

namespace r3dm {

// Replaces every NaN of `g`: GDAL interpolates each one from the valid samples within
// `max_search` samples (its cost grows with that distance); anything farther falls back to the
// ring fill of kernels/height_grid.h. Returns how many samples were NaN; an error when the grid
// holds no valid sample or GDAL fails.
Result<size_t> gdal_fill_nodata(HeightGrid& g, double max_search);

}  // namespace r3dm
