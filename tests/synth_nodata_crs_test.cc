// synth on rasters made here: nodata filled by GDALFillNodata and reported; a feet CRS named
// honestly once it is in metres; --extent errors in both units.
#include <gdal_priv.h>
#include <gtest/gtest.h>
#include <ogr_spatialref.h>

#include <cmath>

#include "runtime/crs_name.h"
#include "runtime/synth/synth.h"
#include "tests/test_util.h"

namespace r3dm {
namespace {

namespace fs = std::filesystem;

// A w x h GeoTIFF of a gentle slope in `epsg` with pixel `px` (CRS units), origin (x0, y0 top),
// nodata -9999 inside the pixel square [h0, h1)^2.
std::string make_dem(const fs::path& f, const std::string& crs, double x0, double y0, double px,
                     int w, int h, int h0, int h1) {
  GDALAllRegister();
  GDALDriver* drv = GetGDALDriverManager()->GetDriverByName("GTiff");
  std::unique_ptr<GDALDataset> ds(drv->Create(f.c_str(), w, h, 1, GDT_Float32, nullptr));
  double gt[6] = {x0, px, 0, y0, 0, -px};
  ds->SetGeoTransform(gt);
  OGRSpatialReference srs;
  srs.SetFromUserInput(crs.c_str());
  ds->SetSpatialRef(&srs);
  std::vector<float> z(size_t(w) * size_t(h));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      z[size_t(y) * size_t(w) + size_t(x)] =
          (x >= h0 && x < h1 && y >= h0 && y < h1) ? -9999.0f : float(50 + 0.03 * x + 0.01 * y);
  GDALRasterBand* b = ds->GetRasterBand(1);
  b->SetNoDataValue(-9999);
  EXPECT_EQ(b->RasterIO(GF_Write, 0, 0, w, h, z.data(), w, h, GDT_Float32, 0, 0), CE_None);
  return f.string();
}

TEST(SynthNodata, FilledWithGdalAndReported) {
  const fs::path dir = test::temp_dir("synth_nodata");
  // 256 m x 256 m at 1 m in SWEREF 99 TM, tile-aligned; a 64 m x 64 m hole: 1/16 of the samples.
  SynthOptions o;
  o.dem = make_dem(dir / "holed.tif", "EPSG:3006", 536832, 6475264, 1.0, 256, 256, 96, 160);
  o.out = dir / "ds";
  o.texture_size = 32;
  auto s = synth(o);
  ASSERT_TRUE(s.ok()) << s.status().message();
  // The hole, grown by the one-pixel reach of bilinear sampling, and the outermost half pixel
  // (nodes beyond the last pixel centres): at most (66 * 66 + 2 * 256) / 256^2 = 7.4 %.
  EXPECT_GE(s->nodata_filled, 1.0 / 16);
  EXPECT_LE(s->nodata_filled, (66.0 * 66 + 2 * 256) / (256.0 * 256));
  EXPECT_TRUE(s->source_crs.empty());  // already metric: nothing converted
  std::string out;
  ASSERT_EQ(test::run(std::string(R3DM_CLI) + " synth --force --texture-size 32 --dem " + o.dem +
                          " --out " + o.out.string(),
                      &out),
            0)
      << out;
  char line[64];
  std::snprintf(line, sizeof line, "synth: filled %.1f %% nodata", 100 * s->nodata_filled);
  EXPECT_NE(out.find(line), std::string::npos) << out;
}

// Options for a dataset from a DEM in `crs` (feet): 300 x 200 cells of 3 ft near Eugene,
// Oregon, into dir/ds.
SynthOptions feet_options(const fs::path& dir, const std::string& crs) {
  SynthOptions o;
  o.dem = make_dem(dir / "feet.tif", crs, 636000, 849500, 3.0, 300, 200, 0, 0);
  o.out = dir / "ds";
  o.texture_size = 32;
  return o;
}

// EPSG:2994 is in international feet.
TEST(SynthCrs, FeetRasterGetsAnHonestMetricNameAndExtentErrorsInBothUnits) {
  const fs::path dir = test::temp_dir("synth_feet");
  SynthOptions o = feet_options(dir, "EPSG:2994");
  auto s = synth(o);
  ASSERT_TRUE(s.ok()) << s.status().message();
  EXPECT_EQ(s->source_crs, "EPSG:2994 (NAD83(HARN) / Oregon GIC Lambert (ft))");
  EXPECT_EQ(s->source_unit, "foot");
  EXPECT_EQ(crs_display_name(s->hcs),
            "NAD83(HARN) / Oregon GIC Lambert (metre, converted from EPSG:2994 in foot)");
  EXPECT_NE(s->hcs.find("LENGTHUNIT[\"metre\",1"), std::string::npos);
  // An extent off the data: the message gives the data's extent in metres and in feet.
  o.extent = std::array<double, 4>{0, 0, 10, 10};
  o.out = dir / "never";
  auto e = synth(o);
  ASSERT_FALSE(e.ok());
  const std::string m = e.status().message();
  EXPECT_NE(m.find("--extent (metres, in the dataset CRS) does not overlap"), std::string::npos)
      << m;
  char metres[64], feet[64];
  std::snprintf(metres, sizeof metres, "x %.1f..", (636000 + 1.5) * 0.3048);
  std::snprintf(feet, sizeof feet, "(x %.1f..", 636000 + 1.5);
  EXPECT_NE(m.find(metres), std::string::npos) << m;
  EXPECT_NE(m.find(feet), std::string::npos) << m;
  EXPECT_NE(m.find("foot, the raster's own unit"), std::string::npos) << m;
  EXPECT_FALSE(fs::exists(dir / "never"));
}

// Lidar DEMs in the US are often tagged with a compound CRS in feet (EPSG:2994+6360: NAVD88 in US
// survey feet). The dataset keeps the horizontal part, converted to metres, and the vertical
// datum in metres, as its heights now are: it was the whole compound with the projection lost,
// and the foot vertical CRS, so that no manifest planned against it.
TEST(SynthCrs, ACompoundFeetRasterKeepsItsProjectionAndItsDatumInMetres) {
  const fs::path dir = test::temp_dir("synth_compound_feet");
  const SynthOptions o = feet_options(dir, "EPSG:2994+6360");
  auto s = synth(o);
  ASSERT_TRUE(s.ok()) << s.status().message();
  EXPECT_EQ(crs_display_name(s->hcs),
            "NAD83(HARN) / Oregon GIC Lambert (metre, converted from EPSG:2994 in foot)");
  EXPECT_NE(s->vcs.find("converted from EPSG:6360"), std::string::npos) << s->vcs;
  EXPECT_NE(s->vcs.find("LENGTHUNIT[\"metre\",1"), std::string::npos) << s->vcs;
  // Heights: the slope's 50 US ft at the raster's corner are 15.24 m, within its 0.03 ft steps.
  EXPECT_NEAR(s->extent[2], 50 * 1200.0 / 3937.0, 0.1);
  // A flatten height in the raster's own CRS (US feet) lands at the same metres.
  const double x = 0.5 * (s->extent[0] + s->extent[3]) / 0.3048,
               y = 0.5 * (s->extent[1] + s->extent[4]) / 0.3048;
  char poly[256];
  std::snprintf(poly, sizeof poly, "[[%.1f, %.1f], [%.1f, %.1f], [%.1f, %.1f]]", x, y, x + 30, y,
                x + 30, y + 30);
  Diagnostics d;
  auto p = test::plan_manifest(dir / "m.toml",
                               std::string("schema_version = 1\ncrs = \"EPSG:2994+6360\"\n\n") +
                                   "[[edit]]\nid = \"f\"\nkind = \"flatten\"\nheight = 60.0\n" +
                                   "[edit.footprint]\npolygon = " + poly + "\n",
                               o.out, d);
  ASSERT_TRUE(p) << d.render();
  EXPECT_NEAR(std::get<FlattenOp>(p->edits[0].op).c, 60 * 1200.0 / 3937.0, 1e-3);
}

}  // namespace
}  // namespace r3dm
