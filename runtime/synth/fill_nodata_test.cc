#include "runtime/synth/fill_nodata.h"

#include <gtest/gtest.h>

#include <cmath>

namespace r3dm {
namespace {

// A tilted plane with a bump, and a square hole of nodata in the middle.
HeightGrid holed(int n, int hole0, int hole1) {
  HeightGrid g;
  g.width = g.height = n;
  g.z.resize(size_t(n) * size_t(n));
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const bool hole = x >= hole0 && x < hole1 && y >= hole0 && y < hole1;
      g.z[size_t(y) * size_t(n) + size_t(x)] =
          hole ? NAN : float(100 + 0.05 * x + 0.02 * y + 2 * std::sin(x / 9.0));
    }
  return g;
}

// Largest |discrete Laplacian| over the filled cells: streaks and ridges show up as large values.
double roughness(const HeightGrid& g, int hole0, int hole1) {
  double worst = 0;
  for (int y = hole0; y < hole1; ++y)
    for (int x = hole0; x < hole1; ++x) {
      auto z = [&](int i, int j) { return double(g.z[size_t(j) * size_t(g.width) + size_t(i)]); };
      worst = std::max(
          worst, std::fabs(z(x - 1, y) + z(x + 1, y) + z(x, y - 1) + z(x, y + 1) - 4 * z(x, y)));
    }
  return worst;
}

TEST(FillNodata, GdalFillIsSmootherThanTheRingFillAndCountsTheHole) {
  HeightGrid gdal = holed(128, 40, 88), ring = gdal;
  auto filled = gdal_fill_nodata(gdal, 64);
  ASSERT_TRUE(filled.ok()) << filled.status().message();
  EXPECT_EQ(*filled, size_t(48 * 48));
  for (float v : gdal.z) ASSERT_FALSE(std::isnan(v));
  ASSERT_TRUE(fill_nodata(ring));
  const double r_gdal = roughness(gdal, 40, 88), r_ring = roughness(ring, 40, 88);
  // Every filled height lies within the range of the data around the hole.
  for (int y = 40; y < 88; ++y)
    for (int x = 40; x < 88; ++x) {
      const float v = gdal.z[size_t(y) * 128 + size_t(x)];
      EXPECT_GT(v, 97.0f);
      EXPECT_LT(v, 110.0f);
    }
  RecordProperty("roughness_gdal", std::to_string(r_gdal));
  RecordProperty("roughness_ring", std::to_string(r_ring));
  EXPECT_LT(r_gdal, 0.5 * r_ring) << "GDALFillNodata roughness " << r_gdal << " vs ring fill "
                                  << r_ring;
}

TEST(FillNodata, BeyondTheSearchDistanceTheRingFillFinishes) {
  HeightGrid g = holed(128, 20, 108);  // the hole's centre is 44 samples from the data
  auto filled = gdal_fill_nodata(g, 8);
  ASSERT_TRUE(filled.ok());
  EXPECT_EQ(*filled, size_t(88 * 88));
  for (float v : g.z) ASSERT_FALSE(std::isnan(v));
}

TEST(FillNodata, NothingToFillAndNothingToFillFrom) {
  HeightGrid full = holed(16, 0, 0);
  auto none = gdal_fill_nodata(full, 64);
  ASSERT_TRUE(none.ok());
  EXPECT_EQ(*none, 0u);
  HeightGrid empty = holed(16, 0, 16);
  EXPECT_FALSE(gdal_fill_nodata(empty, 64).ok());
}

}  // namespace
}  // namespace r3dm
