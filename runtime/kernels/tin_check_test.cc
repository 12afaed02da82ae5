#include "runtime/kernels/tin_check.h"

#include <gtest/gtest.h>

namespace r3dm {
namespace {

// A 2 x 2 grid of unit squares, two counter-clockwise triangles each.
std::vector<float> grid_xyz() {
  std::vector<float> xyz;
  for (int j = 0; j <= 2; ++j)
    for (int i = 0; i <= 2; ++i) xyz.insert(xyz.end(), {float(i), float(j), 0.5f * float(i)});
  return xyz;
}
std::vector<uint32_t> grid_tris() {
  std::vector<uint32_t> t;
  for (uint32_t j = 0; j < 2; ++j)
    for (uint32_t i = 0; i < 2; ++i) {
      const uint32_t a = j * 3 + i, b = a + 1, c = a + 3, d = a + 4;
      t.insert(t.end(), {a, b, d, a, d, c});
    }
  return t;
}

TEST(TinCheck, AcceptsAGridAndDropsStitchingTriangles) {
  auto t = grid_tris();
  t.insert(t.end(), {4, 4, 5});  // (a strip's degenerate stitch)
  EXPECT_EQ(tin_problem(grid_xyz(), t), std::nullopt);
  EXPECT_EQ(t, grid_tris());
}

TEST(TinCheck, RefusesAClockwiseTriangle) {
  auto t = grid_tris();
  std::swap(t[1], t[2]);
  const auto p = tin_problem(grid_xyz(), t);
  ASSERT_TRUE(p);
  EXPECT_NE(p->find("clockwise"), std::string::npos);
}

TEST(TinCheck, RefusesATriangleTwice) {
  auto t = grid_tris();
  t.insert(t.end(), {0, 1, 4});
  const auto p = tin_problem(grid_xyz(), t);
  ASSERT_TRUE(p);
  EXPECT_NE(p->find("same direction"), std::string::npos);
}

TEST(TinCheck, RefusesOverlappingTriangles) {
  // A second copy of the grid over vertices of their own: no edge in the same direction twice,
  // all counter-clockwise, but the square is covered twice.
  auto xyz = grid_xyz();
  const auto first = xyz;
  xyz.insert(xyz.end(), first.begin(), first.end());
  auto t = grid_tris();
  for (uint32_t i : grid_tris()) t.push_back(i + 9);
  const auto p = tin_problem(xyz, t);
  ASSERT_TRUE(p);
  EXPECT_NE(p->find("overlap"), std::string::npos);
}

TEST(TinCheck, ATriangleListReadAsAStripIsRefused) {
  // What a tile whose DrawElements mode says GL_TRIANGLE_STRIP over triangle-list indices reads
  // as (osg::TriangleIndexFunctor: every window of three, odd ones reversed).
  const auto list = grid_tris();
  std::vector<uint32_t> strip;
  for (size_t i = 0; i + 2 < list.size(); ++i)
    if (i % 2 == 0)
      strip.insert(strip.end(), {list[i], list[i + 1], list[i + 2]});
    else
      strip.insert(strip.end(), {list[i], list[i + 2], list[i + 1]});
  EXPECT_TRUE(tin_problem(grid_xyz(), strip));
}

}  // namespace
}  // namespace r3dm
