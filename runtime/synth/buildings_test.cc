#include "runtime/synth/buildings.h"

#include <gtest/gtest.h>

#include <cmath>

namespace r3dm {
namespace {

// A flat ground at z = 100 over 1 km.
class Flat : public HeightSource {
 public:
  std::optional<double> height(double, double) const override { return 100.0; }
  std::array<double, 4> extent() const override { return {0, 0, 1000, 1000}; }
  double resolution() const override { return 1.0; }
  std::string hcs() const override { return "EPSG:3006"; }
  std::string vcs() const override { return ""; }
};

TEST(Buildings, DeterministicInsideTheExtentSomeTouching) {
  const auto a = make_buildings(300, {0, 0, 1000, 1000}, 4);
  const auto b = make_buildings(300, {0, 0, 1000, 1000}, 4);
  ASSERT_EQ(a.size(), 300u);
  size_t touching = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].centre, b[i].centre);
    for (const auto& p : a[i].footprint()) {
      EXPECT_GT(p[0], 10);
      EXPECT_LT(p[0], 990);
    }
    if (i > 0 && a[i].angle == a[i - 1].angle) {
      // Against the previous blob: centre distance is the sum of half widths (+ the walls).
      const double d =
          std::hypot(a[i].centre[0] - a[i - 1].centre[0], a[i].centre[1] - a[i - 1].centre[1]);
      const double w = a[i].half_w + a[i - 1].half_w;
      EXPECT_TRUE(std::fabs(d - w) < 1e-9 || std::fabs(d - w - 2 * kSoftWall) < 1e-9);
      ++touching;
    }
  }
  EXPECT_GT(touching, 50u);
  EXPECT_LT(touching, 150u);
}

TEST(Buildings, RaisesRoofsInsideAndKeepsTheGroundOutside) {
  auto blobs = make_buildings(50, {0, 0, 1000, 1000}, 9);
  auto src = with_buildings(std::make_unique<Flat>(), blobs, 9);
  for (const BuildingBlob& k : blobs) {
    const double z = *src->height(k.centre[0], k.centre[1]);
    EXPECT_GT(z, 100 + k.height - 0.2);  // roof (ridge and noise on top, noise >= -0.15)
    // Just outside the footprint's corner: the ground, unless another blob stands there.
    const auto f = k.footprint();
    const double cx = f[0][0] + (f[0][0] - k.centre[0]) * 0.01;
    const double cy = f[0][1] + (f[0][1] - k.centre[1]) * 0.01;
    const double g = *src->height(cx, cy);
    EXPECT_TRUE(g == 100.0 || g > 100.0) << "never below the ground";
  }
  EXPECT_EQ(*src->height(2, 2), 100.0);  // the 10 m margin has no blob
}

TEST(Buildings, GeoJsonHasOneClosedPolygonPerBlob) {
  const auto blobs = make_buildings(3, {0, 0, 1000, 1000}, 1);
  const std::string j = buildings_geojson(blobs, "EPSG:3006");
  EXPECT_NE(j.find("\"name\": \"EPSG:3006\""), std::string::npos);
  size_t n = 0;
  for (size_t at = j.find("\"Polygon\""); at != std::string::npos;
       at = j.find("\"Polygon\"", at + 1))
    ++n;
  EXPECT_EQ(n, 3u);
  EXPECT_NE(j.find("\"id\": 2"), std::string::npos);
  EXPECT_EQ(j, buildings_geojson(blobs, "EPSG:3006"));
}

}  // namespace
}  // namespace r3dm
