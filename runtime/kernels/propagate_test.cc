#include "runtime/kernels/propagate.h"

#include <gtest/gtest.h>

namespace r3dm {
namespace {

// One 64 m tile at (0, 0) as a 3 x 3 vertex grid, heights z(x, y) = 100 + x / 64.
WorldMesh tile_mesh(double lift_centre) {
  WorldMesh m;
  for (int j = 0; j <= 2; ++j)
    for (int i = 0; i <= 2; ++i) {
      const double x = 32.0 * i, y = 32.0 * j;
      m.add(x, y, 100 + x / 64 + (i == 1 && j == 1 ? lift_centre : 0), 0, 0);
    }
  for (uint32_t j = 0; j < 2; ++j)
    for (uint32_t i = 0; i < 2; ++i) {
      const uint32_t a = j * 3 + i, b = a + 1, c = a + 3, d = a + 4;
      m.tri.insert(m.tri.end(), {a, b, d, a, d, c});
    }
  return m;
}

std::unique_ptr<DeltaField> field(double lift) {
  auto f = std::make_unique<DeltaField>();
  f->add_tile(0, 0, tile_mesh(0), tile_mesh(lift));
  f->finish(64, 0, 0);
  return f;
}

TEST(Propagate, RaycastIsTheChangeOfTheFinestSurfaceUnderThePoint) {
  const auto owner = field(4.0);
  const DeltaField& f = *owner;
  EXPECT_NEAR(f.raycast(32, 32), 4.0, 1e-9);  // the lifted vertex
  EXPECT_NEAR(f.raycast(16, 32), 2.0, 1e-9);  // half way to it along a triangle edge
  EXPECT_NEAR(f.raycast(0.5, 63.5), 0.0, 1e-9) << "a corner triangle the lift does not reach";
  EXPECT_EQ(f.raycast(200, 200), 0.0) << "outside every tile of the edit (nearest: a corner)";
  // Where no finest tile lies (a nodata hole beside the lifted one): the nearest vertex's change,
  // not none.
  auto lifted = std::make_unique<DeltaField>();
  WorldMesh up = tile_mesh(0);
  for (double& z : up.z) z += 3;
  lifted->add_tile(0, 0, tile_mesh(0), up);
  lifted->finish(64, 0, 0);
  EXPECT_NEAR(lifted->raycast(70, 32), 3.0, 1e-9);
}

TEST(Propagate, NearestAndLinearAgree) {
  const auto owner = field(-3.0);
  const DeltaField& f = *owner;
  for (double x : {1.0, 20.0, 31.0, 40.0, 63.0})
    for (double y : {2.0, 30.0, 45.0}) EXPECT_EQ(f.nearest(x, y), f.linear(x, y)) << x << " " << y;
  EXPECT_EQ(f.nearest(33, 31), -3.0);
  EXPECT_EQ(f.nearest(1, 1), 0.0);
}

TEST(Propagate, SampleDispatchesOnThePropagation) {
  const auto owner = field(2.0);
  const DeltaField& f = *owner;
  EXPECT_EQ(f.sample(Propagation::kDirect, 32, 32), 0.0);
  EXPECT_EQ(f.sample(Propagation::kRaycast, 30, 31), f.raycast(30, 31));
  EXPECT_EQ(f.sample(Propagation::kNearest, 30, 31), f.nearest(30, 31));
  EXPECT_EQ(f.sample(Propagation::kLinear, 30, 31), f.linear(30, 31));
}

}  // namespace
}  // namespace r3dm
