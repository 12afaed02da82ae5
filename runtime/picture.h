#pragma once
// Georeferenced top-down pictures of surfaces, shared by `snapshot` and `diff --images`:
// triangles rasterized into a height grid (the highest surface wins, so models stand on the
// terrain), hillshaded with a fixed colour range, or dz drawn with a diverging ramp, legend and
// scale bar; encoded by extension (PNG or JPEG) with a world file (.pgw / .jgw) and a .prj, so
// the picture lies exactly over the map in QGIS.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "runtime/result.h"

namespace r3dm {

// A north-up grid of heights: pixel (0, 0) is the north-west corner of `bbox`.
struct HeightRaster {
  std::array<double, 4> bbox{0, 0, 0, 0};  // xmin ymin xmax ymax
  double pixel = 1;
  int width = 0, height = 0;
  std::vector<double> z;  // NaN where nothing was drawn

  // An empty raster over bbox; an input error when it is empty or over 64 million pixels.
  static Result<HeightRaster> over(const std::array<double, 4>& bbox, double pixel);
  double& at(int x, int y) { return z[size_t(y) * size_t(width) + size_t(x)]; }
  double at(int x, int y) const { return z[size_t(y) * size_t(width) + size_t(x)]; }
};

// Draws triangles (xyz: 3 doubles per vertex in the raster's CRS; tri: indices), keeping the
// highest z per pixel.
void rasterize(HeightRaster& r, const std::vector<double>& xyz, const std::vector<uint32_t>& tri);

struct Rgb {
  int width = 0, height = 0;
  std::vector<uint8_t> px;  // 3 bytes per pixel, row 0 at the top
};

// Hillshade coloured by height over the fixed range [zlo, zhi] (the same range for a before and
// an after picture, so an untouched pixel has the same colour in both).
Rgb hillshade(const HeightRaster& r, double zlo, double zhi, double z_exaggeration = 2.0);

// after - before: blue where ground was cut, red where it was filled, white where unchanged,
// saturated at +-range metres; a legend (ramp with its bounds in metres) and a scale bar are
// drawn in the lower-left corner.
Rgb dz_picture(const HeightRaster& before, const HeightRaster& after, double range);

// The image format of `file` by its extension: "PNG" (.png) or "JPEG" (.jpg, .jpeg); an input
// error naming the file otherwise.
Result<std::string> image_format(const std::filesystem::path& file);

// Writes the image (new files, renamed into place) and beside it the world file (.pgw for PNG,
// .jgw for JPEG: pixel size and the centre of the top-left pixel) and the .prj (the CRS as
// WKT) of `crs` (anything GDAL's SetFromUserInput reads; "" = no .prj).
Status write_picture(const std::filesystem::path& file, const Rgb& image, const HeightRaster& geo,
                     const std::string& crs);

}  // namespace r3dm
