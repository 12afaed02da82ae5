#include "runtime/kernels/height_ops.h"

#include <gtest/gtest.h>

#include <cmath>

namespace r3dm {
namespace {

// A 10 m square at the origin with a 2 m hole in its middle.
HeightOp square_op(HeightOp::Kind kind, double blend) {
  HeightOp op;
  op.kind = kind;
  op.outers = {{{0, 0}, {10, 0}, {10, 10}, {0, 10}}};
  op.holes = {{{{4, 4}, {4, 6}, {6, 6}, {6, 4}}}};  // clockwise
  op.blend = blend;
  return op;
}

TEST(HeightOps, WeightIsOneInsideZeroBeyondTheBandAndSmoothBetween) {
  const HeightOp op = square_op(HeightOp::Kind::kFlatten, 4);
  EXPECT_EQ(op.weight(2, 2), 1.0);
  EXPECT_LT(op.weight(5, 5), 1.0) << "a hole is not inside the footprint";
  EXPECT_GT(op.weight(5, 5), 0.0) << "but it is within the band of the hole's ring";
  EXPECT_EQ(op.weight(14.5, 5), 0.0);
  EXPECT_EQ(op.weight(-4.0, 5), 0.0) << "exactly at the band's outer edge";
  double last = 1.0;
  for (double d = 0.25; d < 4; d += 0.25) {  // monotone across the band
    const double w = op.weight(10 + d, 5);
    EXPECT_GT(w, 0.0);
    EXPECT_LT(w, last);
    last = w;
  }
  // C1 smoothstep: the weight at the band's middle is 1/2.
  EXPECT_NEAR(op.weight(12, 5), 0.5, 1e-12);
}

TEST(HeightOps, ApplyLeavesUntouchedHeightsBitForBit) {
  HeightOp op = square_op(HeightOp::Kind::kFlatten, 2);
  op.c = 50;
  const double z = 123.456789012345;
  EXPECT_EQ(op.apply(20, 20, z), z);
  EXPECT_EQ(op.apply(12.0, 5, z), z) << "exactly at the band's outer edge";
  op.blend = 0;
  EXPECT_EQ(op.apply(5, 5, z), z) << "inside the hole, without a band";
  EXPECT_FALSE(op.touches(5, 5));
  EXPECT_TRUE(op.touches(1, 1));
}

TEST(HeightOps, FlattenModesCutAndFill) {
  HeightOp op = square_op(HeightOp::Kind::kFlatten, 0);
  op.c = 10;
  op.mode = HeightOp::Mode::kBoth;
  EXPECT_EQ(op.apply(1, 1, 12), 10);
  EXPECT_EQ(op.apply(1, 1, 8), 10);
  op.mode = HeightOp::Mode::kCut;  // only lowers
  EXPECT_EQ(op.apply(1, 1, 12), 10);
  EXPECT_EQ(op.apply(1, 1, 8), 8);
  op.mode = HeightOp::Mode::kFill;  // only raises
  EXPECT_EQ(op.apply(1, 1, 12), 12);
  EXPECT_EQ(op.apply(1, 1, 8), 10);
}

TEST(HeightOps, PlaneTargetAndOffsetWithBlend) {
  HeightOp plane = square_op(HeightOp::Kind::kFlatten, 0);
  plane.a = 0.1, plane.b = -0.2, plane.c = 3;
  EXPECT_DOUBLE_EQ(plane.apply(2, 3, 0), 0.1 * 2 - 0.2 * 3 + 3);
  HeightOp off = square_op(HeightOp::Kind::kOffset, 4);
  off.dz = -2;
  EXPECT_EQ(off.apply(1, 1, 7), 5);
  EXPECT_NEAR(off.apply(12, 5, 7), 7 - 1, 1e-12) << "half the offset at the band's middle";
}

TEST(HeightOps, BoundsAreTheFootprintGrownByTheBand) {
  const auto b = square_op(HeightOp::Kind::kOffset, 1.5).bounds();
  EXPECT_EQ(b[0], -1.5);
  EXPECT_EQ(b[1], -1.5);
  EXPECT_EQ(b[2], 11.5);
  EXPECT_EQ(b[3], 11.5);
}

// touch_radius is what lets a walk skip points (coarse_tile.cc's exit points): every point
// closer than it must be touched, and it is 0 exactly where the point is not. Checked around
// random points of a footprint with a hole, a second polygon, a large (indexed) ring, and
// blends from none to wide, with candidates at the radius's edge where rounding would show.
TEST(HeightOps, TouchRadiusHoldsOnlyTouchedPoints) {
  std::vector<std::array<double, 2>> big;  // a 200-point ring: indexed
  for (int i = 0; i < 200; ++i) {
    const double a = 2 * M_PI * i / 200, r = 6 + std::sin(7 * a);
    big.push_back({30 + r * std::cos(a), 5 + r * std::sin(a)});
  }
  uint64_t seed = 12345;
  auto uniform = [&](double lo, double hi) {
    seed = seed * 6364136223846793005ull + 1442695040888963407ull;
    return lo + (hi - lo) * double(seed >> 11) / double(1ull << 53);
  };
  size_t inside = 0, band = 0, outside = 0;
  for (double blend : {0.0, 0.5, 4.0}) {
    HeightOp op = square_op(HeightOp::Kind::kFlatten, blend);
    op.outers.push_back(big);
    op.holes.emplace_back();
    // (Right at the band's outer edge and the footprint's: the radius is tiny but not 0.)
    for (double d : {1e-9, 1e-7, 5e-5})
      for (const double x : {10 + std::max(blend, kOnEdge) - d, 10 + d})
        EXPECT_GT(op.touch_radius(x, 5), 0.0) << x << " blend " << blend;
    for (int i = 0; i < 4000; ++i) {
      const double x = uniform(-6, 42), y = uniform(-6, 16);
      const double r = op.touch_radius(x, y);
      ASSERT_EQ(r > 0, op.touches(x, y)) << x << ", " << y << " blend " << blend;
      if (!(r > 0)) {
        ++outside;
        continue;
      }
      (op.weight(x, y) >= 1 ? inside : band) += 1;
      for (int k = 0; k < 16; ++k) {
        const double a = uniform(0, 2 * M_PI), t = k < 8 ? 1 - 1e-12 : uniform(0, 1);
        const double qx = x + t * r * std::cos(a), qy = y + t * r * std::sin(a);
        EXPECT_TRUE(op.touches(qx, qy)) << qx << ", " << qy << " within " << r << " of " << x
                                        << ", " << y << " blend " << blend;
      }
    }
  }
  EXPECT_GT(inside, 1000u);
  EXPECT_GT(band, 500u);
  EXPECT_GT(outside, 1000u);
}

}  // namespace
}  // namespace r3dm
