#include "runtime/picture.h"

#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "runtime/crs_check.h"
#include "runtime/safe_write.h"

namespace r3dm {

namespace fs = std::filesystem;

Result<HeightRaster> HeightRaster::over(const std::array<double, 4>& b, double pixel) {
  if (!std::isfinite(pixel) || !(pixel > 0))
    return Status::input_error("the pixel size is not a finite number above 0");
  for (double v : b)
    if (!std::isfinite(v)) return Status::input_error("the picture area is not finite");
  if (!(b[2] > b[0]) || !(b[3] > b[1])) return Status::input_error("empty picture area");
  const double w = std::ceil((b[2] - b[0]) / pixel), h = std::ceil((b[3] - b[1]) / pixel);
  if (w * h > 64e6)
    return Status::input_error("picture too large; use a coarser pixel or a smaller area");
  HeightRaster r;
  r.bbox = {b[0], b[3] - h * pixel, b[0] + w * pixel, b[3]};  // whole pixels, north-west fixed
  r.pixel = pixel;
  r.width = int(w), r.height = int(h);
  r.z.assign(size_t(r.width) * size_t(r.height), NAN);
  return r;
}

void rasterize(HeightRaster& r, const std::vector<double>& xyz, const std::vector<uint32_t>& tri) {
  for (size_t t = 0; t + 2 < tri.size(); t += 3) {
    double px[3], py[3], pz[3];
    for (int i = 0; i < 3; ++i) {
      const size_t v = tri[t + size_t(i)];
      px[i] = (xyz[3 * v] - r.bbox[0]) / r.pixel;
      py[i] = (r.bbox[3] - xyz[3 * v + 1]) / r.pixel;  // row 0 at the top (north)
      pz[i] = xyz[3 * v + 2];
    }
    const double area = (px[1] - px[0]) * (py[2] - py[0]) - (py[1] - py[0]) * (px[2] - px[0]);
    if (area == 0) continue;
    const int x0 = std::max(0, int(std::floor(std::min({px[0], px[1], px[2]}))));
    const int x1 = std::min(r.width - 1, int(std::ceil(std::max({px[0], px[1], px[2]}))));
    const int y0 = std::max(0, int(std::floor(std::min({py[0], py[1], py[2]}))));
    const int y1 = std::min(r.height - 1, int(std::ceil(std::max({py[0], py[1], py[2]}))));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const double qx = x + 0.5, qy = y + 0.5;
        const double w0 = ((px[1] - qx) * (py[2] - qy) - (py[1] - qy) * (px[2] - qx)) / area;
        const double w1 = ((px[2] - qx) * (py[0] - qy) - (py[2] - qy) * (px[0] - qx)) / area;
        const double w2 = 1 - w0 - w1;
        if (w0 < -1e-9 || w1 < -1e-9 || w2 < -1e-9) continue;
        const double zz = w0 * pz[0] + w1 * pz[1] + w2 * pz[2];
        double& cell = r.at(x, y);
        if (std::isnan(cell) || zz > cell) cell = zz;
      }
  }
}

Rgb hillshade(const HeightRaster& r, double lo, double hi, double exaggeration) {
  Rgb img{r.width, r.height, std::vector<uint8_t>(size_t(r.width) * size_t(r.height) * 3, 255)};
  auto z = [&](int x, int y) {
    return r.at(std::clamp(x, 0, r.width - 1), std::clamp(y, 0, r.height - 1));
  };
  for (int y = 0; y < r.height; ++y)
    for (int x = 0; x < r.width; ++x) {
      const double v = z(x, y);
      if (std::isnan(v)) continue;
      double gx = (z(x + 1, y) - z(x - 1, y)) / (2 * r.pixel),
             gy = (z(x, y - 1) - z(x, y + 1)) / (2 * r.pixel);
      if (std::isnan(gx)) gx = 0;
      if (std::isnan(gy)) gy = 0;
      gx *= exaggeration, gy *= exaggeration;
      const double shade =
          std::max(0.0, (gx * 0.5 - gy * 0.5 + std::sqrt(0.5)) / std::sqrt(gx * gx + gy * gy + 1));
      const double t = std::clamp((v - lo) / std::max(1e-9, hi - lo), 0.0, 1.0);
      const double base[3] = {0.35 + 0.5 * t, 0.55 + 0.3 * t, 0.3 + 0.55 * t};
      for (size_t k = 0; k < 3; ++k)
        img.px[(size_t(y) * size_t(r.width) + size_t(x)) * 3 + k] =
            uint8_t(std::clamp(255.0 * base[k] * (0.3 + 0.8 * shade), 0.0, 255.0));
    }
  return img;
}

namespace {

// Diverging ramp: t in [-1, 1], blue (cut) - white - red (fill).
std::array<uint8_t, 3> ramp(double t) {
  t = std::clamp(t, -1.0, 1.0);
  const double a = std::fabs(t);
  const double r = t < 0 ? 1 - 0.8 * a : 1 - 0.1 * a, g = 1 - 0.8 * a,
               b = t < 0 ? 1 - 0.1 * a : 1 - 0.8 * a;
  return {uint8_t(std::lround(255 * r)), uint8_t(std::lround(255 * g)),
          uint8_t(std::lround(255 * b))};
}

// A 3x5 pixel font for the legend's numbers: enough to label metres without a font library.
const char* glyph(char c) {
  switch (c) {
    case '0':
      return "111101101101111";
    case '1':
      return "010110010010111";
    case '2':
      return "111001111100111";
    case '3':
      return "111001111001111";
    case '4':
      return "101101111001001";
    case '5':
      return "111100111001111";
    case '6':
      return "111100111101111";
    case '7':
      return "111001001001001";
    case '8':
      return "111101111101111";
    case '9':
      return "111101111001111";
    case '-':
      return "000000111000000";
    case '+':
      return "000010111010000";
    case '.':
      return "000000000000010";
    case 'm':
      return "000000111111101";
    default:
      return "000000000000000";
  }
}

void fill_rect(Rgb& img, int x0, int y0, int w, int h, std::array<uint8_t, 3> c) {
  for (int y = std::max(0, y0); y < std::min(img.height, y0 + h); ++y)
    for (int x = std::max(0, x0); x < std::min(img.width, x0 + w); ++x)
      for (size_t k = 0; k < 3; ++k)
        img.px[(size_t(y) * size_t(img.width) + size_t(x)) * 3 + k] = c[k];
}

// Text at (x, y), `s` pixels per font pixel; returns the width drawn.
int text(Rgb& img, int x, int y, const std::string& t, int s) {
  int cx = x;
  for (char c : t) {
    const char* g = glyph(c);
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 3; ++i)
        if (g[j * 3 + i] == '1') fill_rect(img, cx + i * s, y + j * s, s, s, {0, 0, 0});
    cx += 4 * s;
  }
  return cx - x;
}

std::string number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, v == std::floor(v) ? "%.0f" : "%.2g", v);
  return b;
}

// The legend (ramp, -range .. +range m) and a scale bar of a round length, lower left.
void legend(Rgb& img, double range, double pixel) {
  const int s = std::max(1, std::min(img.width, img.height) / 160);
  const int bar = std::min(img.width / 3, 100 * s), h = 6 * s, x0 = 4 * s;
  const int y0 = img.height - 2 * h - 16 * s;
  fill_rect(img, x0 - 2 * s, y0 - 2 * s, bar + 4 * s + 40 * s, 2 * h + 20 * s, {255, 255, 255});
  for (int i = 0; i < bar; ++i)
    fill_rect(img, x0 + i, y0, 1, h, ramp(2.0 * i / std::max(1, bar - 1) - 1));
  text(img, x0, y0 + h + s, "-" + number(range), s);
  const std::string right = "+" + number(range) + "m";
  text(img, x0 + bar - int(right.size()) * 4 * s, y0 + h + s, right, s);
  // Scale bar: 1, 2 or 5 times a power of ten, about a third of the legend's width.
  const double want = bar * pixel / 1.5, p10 = std::pow(10, std::floor(std::log10(want)));
  const double len = want / p10 >= 5 ? 5 * p10 : want / p10 >= 2 ? 2 * p10 : p10;
  const int y1 = y0 + h + 8 * s, px = int(std::lround(len / pixel));
  fill_rect(img, x0, y1, px, 2 * s, {0, 0, 0});
  fill_rect(img, x0, y1 - 2 * s, s, 4 * s, {0, 0, 0});
  fill_rect(img, x0 + px - s, y1 - 2 * s, s, 4 * s, {0, 0, 0});
  text(img, x0 + px + 3 * s, y1 - 2 * s, number(len) + "m", s);
}

}  // namespace

Rgb dz_picture(const HeightRaster& before, const HeightRaster& after, double range) {
  Rgb img{after.width, after.height,
          std::vector<uint8_t>(size_t(after.width) * size_t(after.height) * 3, 255)};
  range = range > 0 ? range : 1;
  for (int y = 0; y < after.height; ++y)
    for (int x = 0; x < after.width; ++x) {
      const double a = before.at(x, y), b = after.at(x, y);
      const auto c = std::isnan(a) || std::isnan(b) ? std::array<uint8_t, 3>{200, 200, 200}
                                                    : ramp((b - a) / range);
      fill_rect(img, x, y, 1, 1, c);
    }
  legend(img, range, after.pixel);
  return img;
}

Result<std::string> image_format(const fs::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  if (ext == ".png") return std::string("PNG");
  if (ext == ".jpg" || ext == ".jpeg") return std::string("JPEG");
  return Status::input_error(file.string() + ": pictures are .png or .jpg, not '" + ext + "'");
}

namespace {

// Encodes through GDAL into memory; the bytes, or an error.
Result<std::string> encode(const Rgb& img, const std::string& format) {
  GDALAllRegister();
  GDALDriver* mem = GetGDALDriverManager()->GetDriverByName("MEM");
  GDALDriver* drv = GetGDALDriverManager()->GetDriverByName(format.c_str());
  if (!mem || !drv) return Status::error("GDAL lacks the MEM or " + format + " driver");
  std::unique_ptr<GDALDataset> m(mem->Create("", img.width, img.height, 3, GDT_Byte, nullptr));
  int bands[3] = {1, 2, 3};
  std::vector<uint8_t> px = img.px;
  if (m->RasterIO(GF_Write, 0, 0, img.width, img.height, px.data(), img.width, img.height, GDT_Byte,
                  3, bands, 3, img.width * 3, 1, nullptr) != CE_None)
    return Status::error("cannot fill the image");
  const char* opts[] = {"WORLDFILE=NO", format == "JPEG" ? "QUALITY=92" : nullptr, nullptr};
  const std::string name = "/vsimem/r3dm-picture-" +
                           std::to_string(reinterpret_cast<uintptr_t>(&px)) +
                           (format == "PNG" ? ".png" : ".jpg");
  std::unique_ptr<GDALDataset> out(
      drv->CreateCopy(name.c_str(), m.get(), FALSE, const_cast<char**>(opts), nullptr, nullptr));
  if (!out) return Status::error("cannot encode " + format);
  out.reset();  // flushes into the memory file
  vsi_l_offset size = 0;
  GByte* data = VSIGetMemFileBuffer(name.c_str(), &size, FALSE);
  std::string bytes = data ? std::string(reinterpret_cast<const char*>(data), size_t(size)) : "";
  VSIUnlink(name.c_str());
  if (bytes.empty()) return Status::error("cannot encode " + format);
  return bytes;
}

}  // namespace

Status write_picture(const fs::path& file, const Rgb& img, const HeightRaster& geo,
                     const std::string& crs) {
  auto format = image_format(file);
  if (!format.ok()) return format.status();
  auto bytes = encode(img, *format);
  if (!bytes.ok()) return Status::error(file.string() + ": " + bytes.status().message());
  if (Status s = write_file_atomic(file, *bytes); !s.ok()) return s;
  // World file: x and y pixel size, no rotation, the centre of the top-left pixel.
  char world[256];
  std::snprintf(world, sizeof world, "%.6f\n0.0\n0.0\n%.6f\n%.6f\n%.6f\n", geo.pixel, -geo.pixel,
                geo.bbox[0] + geo.pixel / 2, geo.bbox[3] - geo.pixel / 2);
  fs::path wf = file;
  wf.replace_extension(*format == "PNG" ? ".pgw" : ".jgw");
  if (Status s = write_file_atomic(wf, world); !s.ok()) return s;
  if (crs.empty()) return {};
  if (std::string why = crs_text_problem(crs); !why.empty())
    return Status::input_error(file.string() + ": the CRS for the .prj is not accepted: " + why);
  gdal_proj_offline();
  OGRSpatialReference srs;
  char* wkt = nullptr;
  if (srs.SetFromUserInput(crs.c_str()) != OGRERR_NONE || srs.exportToWkt(&wkt) != OGRERR_NONE)
    return Status::error(file.string() + ": cannot describe the CRS for the .prj");
  const std::string text = std::string(wkt) + "\n";
  CPLFree(wkt);
  fs::path prj = file;
  prj.replace_extension(".prj");
  return write_file_atomic(prj, text);
}

}  // namespace r3dm
