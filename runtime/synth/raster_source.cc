// GDAL-backed height and ortho sources.
#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <mutex>
#include <vector>

#include "runtime/bounds.h"
#include "runtime/crs_check.h"
#include "runtime/crs_name.h"
#include "runtime/synth/height_source.h"

namespace r3dm {

namespace {

void register_gdal() {
  static std::once_flag once;
  std::call_once(once, [] {
    GDALAllRegister();
    CPLSetErrorHandler(CPLQuietErrorHandler);  // errors are reported through Status
  });
  gdal_proj_offline();
}

std::string last_gdal_error() {
  const char* m = CPLGetLastErrorMsg();
  return m && *m ? std::string(" (") + m + ")" : std::string();
}

// Metres per unit of a vertical unit name from GDALRasterBand::GetUnitType; 0 if unknown.
double vertical_unit(std::string u) {
  std::transform(u.begin(), u.end(), u.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  if (u == "m" || u == "metre" || u == "meter" || u == "metres" || u == "meters") return 1.0;
  if (u == "ft" || u == "foot" || u == "feet" || u == "international foot") return 0.3048;
  if (u == "us-ft" || u == "us survey foot" || u == "ftus") return 1200.0 / 3937.0;
  return 0.0;
}

// Raster sampled in metres: x_m = x_unit * to_m.
struct Georef {
  double gt[6];
  double to_m = 1.0;
  int w = 0, h = 0;
  // Continuous pixel coordinates (0,0 = top-left corner of the first pixel).
  void pixel(double x_m, double y_m, double& px, double& py) const {
    px = (x_m / to_m - gt[0]) / gt[1];
    py = (y_m / to_m - gt[3]) / gt[5];
  }
};

class RasterSource final : public HeightSource {
 public:
  std::optional<double> height(double x, double y) const override {
    double px, py;
    g_.pixel(x, y, px, py);
    // Bilinear between pixel centres; nodata if any contributing pixel is nodata.
    const double fx = px - 0.5, fy = py - 0.5;
    if (fx < -0.5 || fy < -0.5 || fx > g_.w - 0.5 || fy > g_.h - 0.5) return std::nullopt;
    const int x0 = std::clamp(int(std::floor(fx)), 0, g_.w - 1),
              y0 = std::clamp(int(std::floor(fy)), 0, g_.h - 1);
    const int x1 = std::min(x0 + 1, g_.w - 1), y1 = std::min(y0 + 1, g_.h - 1);
    const double tx = std::clamp(fx - x0, 0.0, 1.0), ty = std::clamp(fy - y0, 0.0, 1.0);
    const float a = z(x0, y0), b = z(x1, y0), c = z(x0, y1), d = z(x1, y1);
    if (std::isnan(a) || std::isnan(b) || std::isnan(c) || std::isnan(d)) return std::nullopt;
    return ((a * (1 - tx) + b * tx) * (1 - ty) + (c * (1 - tx) + d * tx) * ty) * zscale_;
  }
  std::array<double, 4> extent() const override { return extent_; }
  double resolution() const override { return std::fabs(g_.gt[1]) * g_.to_m; }
  std::string hcs() const override { return hcs_; }
  std::string vcs() const override { return vcs_; }
  double unit_to_metre() const override { return g_.to_m; }
  std::string unit_name() const override { return unit_; }
  std::string source_crs() const override { return source_crs_; }

  float z(int x, int y) const { return data_[size_t(y) * size_t(g_.w) + size_t(x)]; }

  Georef g_;
  double zscale_ = 1;
  std::vector<float> data_;
  std::array<double, 4> extent_{};
  std::string hcs_, vcs_, unit_ = "metre", source_crs_;
};

// The raster's CRS in metres: its EPSG code where it already is metric, else WKT of the same
// CRS with the linear unit changed to metre (false easting/northing converted), renamed so that
// its name says so: "NAD83(HARN) / Oregon GIC Lambert (metre, converted from EPSG:2994 in foot)".
Result<std::string> metric_crs(const OGRSpatialReference* srs, double& to_m, std::string& unit,
                               std::string& source, const std::string& path) {
  if (!srs || srs->IsEmpty())
    return Status::error(path + ": raster has no CRS; assign one with gdal_edit.py -a_srs");
  if (!srs->IsProjected())
    return Status::error(
        path +
        ": raster CRS is not projected; reproject with gdalwarp -t_srs to a metric projected CRS");
  OGRSpatialReference s(*srs);
  // The horizontal part of a compound CRS (EPSG:2994+6360): the vertical one is the vcs's.
  if (s.IsCompound() && s.StripVertical() != OGRERR_NONE)
    return Status::error(path + ": cannot take the horizontal part of the raster CRS");
  s.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  const char* unit_name = nullptr;
  to_m = s.GetLinearUnits(&unit_name);
  if (unit_name) unit = unit_name;
  const char* auth = s.GetAuthorityName(nullptr);
  const char* code = s.GetAuthorityCode(nullptr);
  if (to_m == 1.0 && auth && code && std::string(auth) == "EPSG")
    return std::string("EPSG:") + code;
  const std::string src_code = auth && code ? std::string(auth) + ":" + code : "";
  char* wkt = nullptr;
  if (to_m != 1.0) {
    const char* src_opts[] = {"FORMAT=WKT2_2019", "MULTILINE=NO", nullptr};
    if (s.exportToWkt(&wkt, src_opts) == OGRERR_NONE) source = crs_display_name(wkt);
    CPLFree(wkt);
    wkt = nullptr;
    if (s.SetLinearUnitsAndUpdateParameters(SRS_UL_METER, 1.0) != OGRERR_NONE)
      return Status::error(path + ": cannot express the raster CRS in metres");
    std::string name = s.GetName() ? s.GetName() : "";
    // Drop the old unit from the name: "... Lambert (ft)" -> "... Lambert".
    if (const size_t p = name.rfind(" ("); p != std::string::npos && name.back() == ')') {
      std::string u = name.substr(p + 2, name.size() - p - 3);
      std::transform(u.begin(), u.end(), u.begin(),
                     [](unsigned char c) { return char(std::tolower(c)); });
      if (u.find("ft") != std::string::npos || u.find("foot") != std::string::npos ||
          u.find("feet") != std::string::npos)
        name.erase(p);
    }
    s.SetProjCS((name + " (metre, converted from " + (src_code.empty() ? source : src_code) +
                 " in " + unit + ")")
                    .c_str());
  }
  const char* opts[] = {"FORMAT=WKT2_2019", "MULTILINE=NO", nullptr};
  if (s.exportToWkt(&wkt, opts) != OGRERR_NONE) return Status::error(path + ": cannot export CRS");
  std::string out = wkt;
  CPLFree(wkt);
  // The dataset keeps this text as its CRS: one that names a grid file is refused here, not
  // in every later run.
  if (std::string why = crs_text_problem(out); !why.empty())
    return Status::input_error(path + ": raster CRS is not accepted: " + why);
  return out;
}

// The vertical part of a compound raster CRS as the dataset stores its heights, in metres: its
// code where it is metric (EPSG:5720), else WKT of the same vertical datum in metres, renamed so
// that its name says so (NAVD88 height (ftUS), EPSG:6360: the heights were scaled to metres, so
// declaring the foot CRS would make every height 3.28 times too low to PROJ).
Result<std::string> metric_vertical(const OGRSpatialReference& srs, const std::string& path) {
  const char* auth = srs.GetAuthorityName("COMPD_CS|VERT_CS");
  const char* code = srs.GetAuthorityCode("COMPD_CS|VERT_CS");
  OGRSpatialReference v;
  const std::string id = auth && code ? std::string(auth) + ":" + code : "";
  if (id.empty() || v.SetFromUserInput(id.c_str()) != OGRERR_NONE) return std::string();
  const char* unit_name = nullptr;
  if (v.GetTargetLinearUnits(nullptr, &unit_name) == 1.0) return id;
  const std::string unit = unit_name ? unit_name : "?";
  if (v.SetTargetLinearUnits(nullptr, "metre", 1.0) != OGRERR_NONE)
    return Status::error(path + ": cannot express the raster's vertical CRS in metres");
  char* wkt = nullptr;
  const char* opts[] = {"FORMAT=WKT2_2019", "MULTILINE=NO", nullptr};
  if (v.exportToWkt(&wkt, opts) != OGRERR_NONE)
    return Status::error(path + ": cannot export the vertical CRS");
  std::string out = wkt;
  CPLFree(wkt);
  const std::string name = v.GetName() ? v.GetName() : "";
  std::string renamed = name;  // "NAVD88 height (ftUS)" -> "NAVD88 height"
  if (const size_t p = renamed.rfind(" ("); p != std::string::npos && renamed.back() == ')')
    renamed.erase(p);
  if (const size_t at = out.find("\"" + name + "\""); !name.empty() && at != std::string::npos)
    out.replace(at + 1, name.size(),
                renamed + " (metre, converted from " + id + " in " + unit + ")");
  if (std::string why = crs_text_problem(out); !why.empty())
    return Status::input_error(path + ": raster vertical CRS is not accepted: " + why);
  return out;
}

}  // namespace

Result<std::unique_ptr<HeightSource>> open_raster_source(const std::string& path) {
  register_gdal();
  std::unique_ptr<GDALDataset> ds(
      GDALDataset::Open(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY));
  if (!ds) return Status::error(path + ": GDAL cannot open it as a raster" + last_gdal_error());
  auto src = std::make_unique<RasterSource>();
  Georef& g = src->g_;
  if (ds->GetGeoTransform(g.gt) != CE_None)
    return Status::error(path + ": raster has no geotransform");
  if (g.gt[2] != 0 || g.gt[4] != 0 || g.gt[1] <= 0 || g.gt[5] >= 0)
    return Status::error(path + ": raster must be north-up without rotation; fix with gdalwarp");
  auto crs = metric_crs(ds->GetSpatialRef(), g.to_m, src->unit_, src->source_crs_, path);
  if (!crs.ok()) return crs.status();
  src->hcs_ = *crs;
  g.w = ds->GetRasterXSize();
  g.h = ds->GetRasterYSize();
  if (g.w < 2 || g.h < 2) return Status::error(path + ": raster is smaller than 2 x 2 cells");
  if (size_t(g.w) * size_t(g.h) > (size_t(1) << 31))
    return Status::error(path +
                         ": raster too large for synth (cut it with gdal_translate -srcwin)");
  GDALRasterBand* band = ds->GetRasterBand(1);
  const double zunit = vertical_unit(band->GetUnitType());
  // No vertical unit given: the compound CRS's vertical unit, else the horizontal one.
  double vunit = 0;
  if (const OGRSpatialReference* srs = ds->GetSpatialRef(); srs && srs->IsCompound())
    vunit = srs->GetTargetLinearUnits("COMPD_CS|VERT_CS");
  src->zscale_ = zunit > 0 ? zunit : vunit > 0 ? vunit : g.to_m;
  src->data_.resize(size_t(g.w) * size_t(g.h));
  if (band->RasterIO(GF_Read, 0, 0, g.w, g.h, src->data_.data(), g.w, g.h, GDT_Float32, 0, 0) !=
      CE_None)
    return Status::error(path + ": cannot read band 1" + last_gdal_error());
  int has_nodata = 0;
  const double nodata = band->GetNoDataValue(&has_nodata);
  Bounds2 valid;  // centres of the cells that hold a height
  for (int y = 0; y < g.h; ++y)
    for (int x = 0; x < g.w; ++x) {
      float& v = src->data_[size_t(y) * size_t(g.w) + size_t(x)];
      if ((has_nodata && (v == float(nodata) || (std::isnan(nodata) && std::isnan(v)))) ||
          !std::isfinite(v)) {
        v = NAN;
        continue;
      }
      const double cx = (g.gt[0] + (x + 0.5) * g.gt[1]) * g.to_m,
                   cy = (g.gt[3] + (y + 0.5) * g.gt[5]) * g.to_m;
      valid.add(cx, cy);
    }
  if (valid.empty()) return Status::error(path + ": raster holds no valid height (all nodata)");
  src->extent_ = valid.box();
  // A vertical CRS only where the raster declares a compound CRS.
  if (const OGRSpatialReference* srs = ds->GetSpatialRef(); srs && srs->IsCompound()) {
    auto v = metric_vertical(*srs, path);
    if (!v.ok()) return v.status();
    src->vcs_ = *v;
  }
  return std::unique_ptr<HeightSource>(std::move(src));
}

namespace {

class Ortho final : public OrthoSource {
 public:
  bool sample(double x, double y, double footprint, std::array<double, 3>& rgb) const override {
    double px, py;
    to_pixel(x, y, px, py);
    const double fp = footprint / pixel_m_;
    const int k = std::clamp(int(std::ceil(fp)), 1, 6);
    double acc[3] = {0, 0, 0};
    int n = 0;
    for (int b = 0; b < k; ++b)
      for (int a = 0; a < k; ++a) {
        const double sx = px + ((a + 0.5) / k - 0.5) * fp, sy = py + ((b + 0.5) / k - 0.5) * fp;
        double c[3];
        if (!bilinear(sx, sy, c)) continue;
        for (int i = 0; i < 3; ++i) acc[i] += c[i];
        ++n;
      }
    if (n * 2 < k * k) return false;
    for (int i = 0; i < 3; ++i) rgb[i] = acc[i] / n;
    return true;
  }

  void to_pixel(double x, double y, double& px, double& py) const {
    double tx = x, ty = y;
    if (ct_) ct_->Transform(1, &tx, &ty);
    px = (tx - gt_[0]) / gt_[1];
    py = (ty - gt_[3]) / gt_[5];
  }
  bool valid(int x, int y) const { return mask_[size_t(y) * size_t(w_) + size_t(x)] != 0; }
  bool bilinear(double px, double py, double* c) const {
    const double fx = px - 0.5, fy = py - 0.5;
    if (fx < 0 || fy < 0 || fx > w_ - 1 || fy > h_ - 1) return false;
    const int x0 = std::min(int(fx), w_ - 2), y0 = std::min(int(fy), h_ - 2);
    if (!valid(x0, y0) || !valid(x0 + 1, y0) || !valid(x0, y0 + 1) || !valid(x0 + 1, y0 + 1))
      return false;
    const double tx = fx - x0, ty = fy - y0;
    for (int i = 0; i < 3; ++i) {
      auto p = [&](int xx, int yy) {
        return double(rgb_[(size_t(yy) * size_t(w_) + size_t(xx)) * 3 + size_t(i)]);
      };
      c[i] = (p(x0, y0) * (1 - tx) + p(x0 + 1, y0) * tx) * (1 - ty) +
             (p(x0, y0 + 1) * (1 - tx) + p(x0 + 1, y0 + 1) * tx) * ty;
    }
    return true;
  }

  double gt_[6];
  double pixel_m_ = 1;
  int w_ = 0, h_ = 0;
  std::vector<uint8_t> rgb_, mask_;
  std::unique_ptr<OGRCoordinateTransformation> ct_;
};

}  // namespace

Result<std::unique_ptr<OrthoSource>> open_ortho_source(const std::string& path,
                                                       const std::string& dataset_hcs) {
  register_gdal();
  std::unique_ptr<GDALDataset> ds(
      GDALDataset::Open(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY));
  if (!ds) return Status::error(path + ": GDAL cannot open it as a raster" + last_gdal_error());
  if (ds->GetRasterCount() < 3) return Status::error(path + ": orthophoto needs 3 bands (RGB)");
  auto o = std::make_unique<Ortho>();
  if (ds->GetGeoTransform(o->gt_) != CE_None || o->gt_[2] != 0 || o->gt_[4] != 0 ||
      o->gt_[1] <= 0 || o->gt_[5] >= 0)
    return Status::error(path + ": orthophoto must be georeferenced north-up without rotation");
  const OGRSpatialReference* srs = ds->GetSpatialRef();
  if (!srs || srs->IsEmpty()) return Status::error(path + ": orthophoto has no CRS");
  OGRSpatialReference target(*srs), source;
  target.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  if (std::string why = crs_text_problem(dataset_hcs); !why.empty())
    return Status::input_error("dataset CRS is not accepted: " + why);
  if (source.SetFromUserInput(dataset_hcs.c_str()) != OGRERR_NONE)
    return Status::error("dataset CRS '" + dataset_hcs + "' is not understood by GDAL");
  source.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  o->pixel_m_ = o->gt_[1] * target.GetLinearUnits();
  if (!source.IsSame(&target)) {
    o->ct_.reset(OGRCreateCoordinateTransformation(&source, &target));
    if (!o->ct_)
      return Status::error(path + ": no transformation from the dataset CRS to the orthophoto CRS");
  }
  o->w_ = ds->GetRasterXSize();
  o->h_ = ds->GetRasterYSize();
  if (o->w_ < 2 || o->h_ < 2) return Status::error(path + ": orthophoto smaller than 2 x 2 pixels");
  if (size_t(o->w_) * size_t(o->h_) > (size_t(1) << 30))
    return Status::error(path + ": orthophoto too large");
  const size_t n = size_t(o->w_) * size_t(o->h_);
  o->rgb_.resize(n * 3);
  int bands[3] = {1, 2, 3};
  if (ds->RasterIO(GF_Read, 0, 0, o->w_, o->h_, o->rgb_.data(), o->w_, o->h_, GDT_Byte, 3, bands, 3,
                   int(o->w_) * 3, 1, nullptr) != CE_None)
    return Status::error(path + ": cannot read RGB bands" + last_gdal_error());
  o->mask_.assign(n, 1);
  int has_nodata = 0;
  const double nodata = ds->GetRasterBand(1)->GetNoDataValue(&has_nodata);
  for (size_t i = 0; i < n; ++i) {
    const uint8_t* p = &o->rgb_[i * 3];
    // Declared nodata, or (when none is declared) pure black: no coverage in the photo.
    if (has_nodata ? p[0] == uint8_t(nodata) && p[1] == uint8_t(nodata) && p[2] == uint8_t(nodata)
                   : p[0] == 0 && p[1] == 0 && p[2] == 0)
      o->mask_[i] = 0;
  }
  return std::unique_ptr<OrthoSource>(std::move(o));
}

}  // namespace r3dm
