#include "runtime/kernels/covered_clip.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace r3dm
