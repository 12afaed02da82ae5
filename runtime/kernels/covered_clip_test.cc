#include "runtime/kernels/covered_clip.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

namespace r3dm {
namespace {

HeightOp square(double x0, double y0, double x1, double y1, HeightOp::Kind kind,
                HeightOp::Mode mode = HeightOp::Mode::kBoth) {
  HeightOp op;
  op.kind = kind;
  op.mode = mode;
  op.outers = {{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}};
  op.holes = {{}};
  op.blend = 1.0;
  return op;
}

using Segs = std::vector<ClipSegment>;

TEST(CoveredClip, ALaterFlattenHidesWhatLiesInsideItsFootprint) {
  const Segs first = {{{{-5, 5}, {15, 5}}},   // crosses the later square: both ends stay
                      {{{2, 2}, {8, 8}}},     // wholly inside: gone
                      {{{20, 0}, {30, 0}}}};  // far away: as it was
  const Segs later = {{{{0, 0}, {10, 0}}}};
  const HeightOp a = square(-10, -10, 40, 40, HeightOp::Kind::kOffset);
  const HeightOp b = square(0, 0, 10, 10, HeightOp::Kind::kFlatten);
  const auto out = clip_covered({&first, &later}, {&a, &b});
  ASSERT_EQ(out.size(), 2u);
  ASSERT_EQ(out[0].size(), 3u);
  EXPECT_EQ(out[0][0][0], (std::array<double, 2>{-5, 5}));
  EXPECT_NEAR(out[0][0][1][0], 0, 1e-12);  // cut on the footprint's edge
  EXPECT_NEAR(out[0][1][0][0], 10, 1e-12);
  EXPECT_EQ(out[0][1][1], (std::array<double, 2>{15, 5}));
  EXPECT_EQ(out[0][2], first[2]);
  EXPECT_EQ(out[1], later) << "an edit's own boundary, and nothing after it, is never clipped";
}

TEST(CoveredClip, OnlyAFlattenThatSetsEveryHeightHides) {
  const Segs first = {{{{2, 2}, {8, 8}}}};
  const Segs none;
  for (const HeightOp& later :
       {square(0, 0, 10, 10, HeightOp::Kind::kOffset),
        square(0, 0, 10, 10, HeightOp::Kind::kFlatten, HeightOp::Mode::kCut),
        square(0, 0, 10, 10, HeightOp::Kind::kFlatten, HeightOp::Mode::kFill)}) {
    const auto out = clip_covered({&first, &none}, {nullptr, &later});
    EXPECT_EQ(out[0], first);
  }
  // (and an edit before it hides nothing of it)
  const HeightOp earlier = square(0, 0, 10, 10, HeightOp::Kind::kFlatten);
  EXPECT_EQ(clip_covered({&none, &first}, {&earlier, nullptr})[1], first);
}

TEST(CoveredClip, AHoleKeepsWhatLiesInIt) {
  HeightOp ring = square(0, 0, 10, 10, HeightOp::Kind::kFlatten);
  ring.holes = {{{{4, 4}, {4, 6}, {6, 6}, {6, 4}}}};  // clockwise
  const Segs first = {{{{1, 5}, {9, 5}}}};
  const Segs none;
  const auto out = clip_covered({&first, &none}, {nullptr, &ring});
  ASSERT_EQ(out[0].size(), 1u);
  EXPECT_NEAR(out[0][0][0][0], 4, 1e-12);
  EXPECT_NEAR(out[0][0][1][0], 6, 1e-12);
}

// A boundary just outside a later footprint, or along its edge, stays: the weight's 0.1 mm
// tolerance must not hide it, nor a cut at a corner that rounding misses (projected
// coordinates, any rotation).
TEST(CoveredClip, WhatRunsAlongOrJustOutsideTheFootprintStays) {
  const Segs none;
  {
    const HeightOp j = square(0, 0, 10, 10, HeightOp::Kind::kFlatten);
    const Segs near = {{{{-5, -5e-5}, {15, -5e-5}}}};
    const auto out = clip_covered({&near, &none}, {nullptr, &j});
    ASSERT_EQ(out[0].size(), 1u);
    EXPECT_EQ(out[0][0], near[0]);
  }
  uint64_t seed = 7;
  auto uniform = [&] {
    seed = seed * 6364136223846793005ull + 1442695040888963407ull;
    return double(seed >> 11) / double(1ull << 53);
  };
  for (int trial = 0; trial < 2000; ++trial) {
    const double a = 2 * M_PI * uniform(), c = std::cos(a), sn = std::sin(a);
    const double ox = 6.5e5 + 1000 * uniform(), oy = 6.86e6 + 1000 * uniform();
    auto at = [&](double x, double y) {
      return std::array<double, 2>{ox + c * x - sn * y, oy + sn * x + c * y};
    };
    HeightOp j;
    j.kind = HeightOp::Kind::kFlatten;
    j.outers = {{at(0, 0), at(10, 0), at(10, 10), at(0, 10)}};
    j.holes = {{}};
    const Segs along = {{at(15, 0), at(-5, 0)}};  // J's front edge is part of it
    const auto out = clip_covered({&along, &none}, {nullptr, &j});
    double kept = 0;
    for (const auto& s : out[0]) kept += std::hypot(s[1][0] - s[0][0], s[1][1] - s[0][1]);
    ASSERT_GE(kept, 10.0 - 1e-6) << "trial " << trial << ": the parts beyond J's corners";
  }
}

}  // namespace
}  // namespace r3dm
