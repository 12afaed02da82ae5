#include "runtime/kernels/target_contour.h"

#include <gtest/gtest.h>

namespace r3dm {
namespace {

// Two triangles over the unit square, z = x (0 .. 1), and a flatten at z = 0.25 over all of it.
TEST(TargetContour, TheLineWhereTheSurfaceMeetsTheTarget) {
  WorldMesh m;
  m.add(0, 0, 0, 0, 0), m.add(1, 0, 1, 0, 0), m.add(1, 1, 1, 0, 0), m.add(0, 1, 0, 0, 0);
  m.tri = {0, 1, 2, 0, 2, 3};
  HeightOp op;
  op.outers = {{{-1, -1}, {2, -1}, {2, 2}, {-1, 2}}};
  op.holes = {{}};
  op.c = 0.25;
  op.mode = HeightOp::Mode::kFill;
  const auto segs = target_contour(m, op);
  ASSERT_EQ(segs.size(), 2u);  // one piece of the line x = 0.25 in each triangle
  for (const auto& s : segs) {
    EXPECT_DOUBLE_EQ(s[0][0], 0.25);
    EXPECT_DOUBLE_EQ(s[1][0], 0.25);
  }
  // The shared diagonal's crossing is one point, whichever triangle computes it.
  EXPECT_TRUE(segs[0][0] == segs[1][0] || segs[0][0] == segs[1][1] || segs[0][1] == segs[1][0] ||
              segs[0][1] == segs[1][1]);
  // A target the surface never meets, or one it meets at a corner only: no line.
  op.c = 2;
  EXPECT_TRUE(target_contour(m, op).empty());
  op.c = 1;
  op.b = 0, op.a = 0;
  m.z = {0, 1, 0.5, 0};
  EXPECT_TRUE(target_contour(m, op).size() <= 1u);
  // Out of the operator's reach: nothing. (A new operator: the rings are indexed on first use.)
  HeightOp far;
  far.outers = {{{10, 10}, {11, 10}, {11, 11}}};
  far.holes = {{}};
  far.c = 0.25, far.mode = HeightOp::Mode::kCut;
  m.z = {0, 1, 1, 0};
  EXPECT_TRUE(target_contour(m, far).empty());
}

}  // namespace
}  // namespace r3dm
