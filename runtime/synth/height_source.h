#pragma once
// Where synth gets heights (and optionally colours) from: a GDAL raster or the procedural
// demo terrain. All coordinates are in the dataset CRS, metres.
#include <array>
#include <memory>
#include <optional>
#include <string>

#include "runtime/dataset.h"
#include "runtime/result.h"

namespace r3dm {

class HeightSource {
 public:
  virtual ~HeightSource() = default;
  // Height in metres at a dataset position, nullopt where there is no data.
  virtual std::optional<double> height(double x, double y) const = 0;
  // Bounds of the data (metres, dataset CRS) and the natural sample spacing.
  virtual std::array<double, 4> extent() const = 0;  // xmin ymin xmax ymax
  virtual double resolution() const = 0;
  // The dataset's horizontal and vertical CRS.
  virtual std::string hcs() const = 0;
  virtual std::string vcs() const = 0;
  // The source's own horizontal unit: metres per unit and its name ("metre", "foot", ...), and
  // the source CRS as "EPSG:2994 (name)" when synth converted it to metres ("" otherwise).
  virtual double unit_to_metre() const { return 1.0; }
  virtual std::string unit_name() const { return "metre"; }
  virtual std::string source_crs() const { return ""; }
  // An albedo hint (RGB 0..1) for the generated texture, where the source has one.
  virtual bool albedo(double, double, std::array<double, 3>&) const { return false; }
};

// The embedded demo terrain: about 1 km x 1 km in SWEREF 99 TM + RH2000 near Linkoping,
// with hills, a valley with a stream, rectangular building blobs and noisy landmarks.
// Larger extents repeat the 1024 m feature block with jittered copies. `seed` varies noise.
inline constexpr std::array<double, 4> kDemoExtent = {536576.0, 6474752.0, 537600.0, 6475776.0};
std::unique_ptr<HeightSource> make_procedural_source(std::array<double, 4> extent, uint64_t seed);

// A GDAL raster's first band. A CRS in feet (or any non-metre unit) becomes the same CRS in
// metres, with coordinates and heights converted; the raster must be north-up.
Result<std::unique_ptr<HeightSource>> open_raster_source(const std::string& path);

// An RGB orthophoto for textures, sampled with a box filter matching the texel footprint.
class OrthoSource {
 public:
  virtual ~OrthoSource() = default;
  // Fills rgb (0..255) averaged over the square of side `footprint` metres centred at (x, y);
  // false where the photo has no data there.
  virtual bool sample(double x, double y, double footprint, std::array<double, 3>& rgb) const = 0;
};
// Opens a GDAL raster with 3+ bands; `dataset_hcs` is the CRS its coordinates are asked in.
Result<std::unique_ptr<OrthoSource>> open_ortho_source(const std::string& path,
                                                       const std::string& dataset_hcs);

}  // namespace r3dm
