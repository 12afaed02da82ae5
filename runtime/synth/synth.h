#pragma once
// synth: makes an R3DM dataset (docs/dataset-format.md) from an elevation raster or from the
// procedural demo terrain.
#include <array>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "runtime/progress.h"
#include "runtime/result.h"

namespace r3dm {

struct SynthOptions {
  std::filesystem::path out;
  std::string dem;                              // "" = procedural terrain
  std::string ortho;                            // "" = hillshade + colour ramp texture
  int levels = 0;                               // 0 = enough for at most 2 x 2 root tiles (max 10)
  std::string format = "osgb";                  // or "ive"
  std::optional<std::array<double, 4>> extent;  // xmin ymin xmax ymax, dataset CRS
  uint64_t seed = 1;
  int leaf_level = 15;
  double leaf_size = 64.0;
  int grid_cells = 0;  // samples per tile side; 0 = from the DEM resolution
  int texture_size = 128;
  double tin_error = 0.25;                   // TIN vertical error bound / sample spacing
  std::string date = "2000-01-01T00:00:00";  // meta/date in descriptors; never the clock
  int jobs = 1;
  bool force = false;  // replace an existing dataset at `out`
  // City benchmarks (runtime/synth/buildings.h): this many building blobs raised on the terrain,
  // their footprints written as GeoJSON to `buildings_geojson` (default: beside `out`, named
  // "<out>-buildings.geojson"; never inside the dataset).
  int buildings = 0;
  std::filesystem::path buildings_geojson;
  ProgressFn progress;
};

struct LevelStats {
  size_t tiles = 0, files = 0, vertices = 0, triangles = 0;
};

struct SynthSummary {
  std::map<int, LevelStats> levels;
  size_t bytes = 0;
  double max_tin_error = 0;  // bound used at the leaf level, metres
  double seconds = 0;
  std::string hcs, vcs;
  std::string source_crs,
      source_unit;                 // the raster's CRS and unit where synth converted it to metres
  double nodata_filled = 0;        // fraction of the finest level's samples filled (GDALFillNodata)
  std::array<double, 6> extent{};  // xmin ymin zmin xmax ymax zmax
  // With `buildings`: each blob's footprint (counter-clockwise, as in the GeoJSON, 1 mm
  // rounding aside) and where the GeoJSON went.
  std::vector<std::vector<std::array<double, 2>>> building_footprints;
  std::filesystem::path buildings_geojson;
};

// The options' own ranges (--levels, --grid-cells, --extent, ...), before any file is read: an
// error names the option and its range. synth() checks them first too; the CLI asks first so
// that a bad command line exits as one.
Status check_synth_options(const SynthOptions& options);

// Writes a complete dataset into options.out (through a staging folder renamed at the end;
// an existing `out` is only replaced with `force`).
Result<SynthSummary> synth(const SynthOptions& options);

}  // namespace r3dm
