#include "runtime/exec/tile_work.h"

#include <gtest/gtest.h>

#include <cmath>

namespace r3dm::exec {
namespace {

// Two triangles over the unit square at (100, 200), z = 5.
WorldMesh square() {
  WorldMesh m;
  m.add(100, 200, 5, 0, 0);
  m.add(101, 200, 5, 1, 0);
  m.add(101, 201, 5, 1, 1);
  m.add(100, 201, 5, 0, 1);
  m.tri = {0, 1, 2, 0, 2, 3};
  return m;
}

TEST(TileWork, TriangleSetIgnoresVertexOrderRotationAndDuplicates) {
  const std::array<double, 3> o{100, 200, 0};
  const WorldMesh a = square();
  WorldMesh b;  // the same surface, vertices in another order, one duplicated, triangles rotated
  b.add(100, 201, 5, 0, 1);
  b.add(101, 201, 5, 1, 1);
  b.add(100, 200, 5, 0, 0);
  b.add(101, 200, 5, 1, 0);
  b.add(100, 200, 5, 0, 0);
  b.tri = {1, 0, 4, 3, 1, 2};
  EXPECT_EQ(triangle_set(a, o), triangle_set(b, o));
  WorldMesh c = square();
  c.z[2] += 1e-3;  // 1 mm: above the 0.1 mm rounding
  EXPECT_NE(triangle_set(a, o), triangle_set(c, o));
  WorldMesh flipped = square();
  flipped.tri = {0, 2, 1, 0, 3, 2};  // orientation is part of the surface
  EXPECT_NE(triangle_set(a, o), triangle_set(flipped, o));
}

TEST(TileWork, BorderSetHoldsOnlyVerticesOnTheSquaresBorder) {
  WorldMesh m = square();
  m.add(100.5, 200.5, 7, 0.5f, 0.5f);  // inside
  m.add(100.5, 200, 6, 0.5f, 0);       // on the south border
  const auto b = border_set(m, {100, 200, 101, 201});
  EXPECT_EQ(b.size(), 5u);
  for (const auto& p : b) EXPECT_NE(p, (std::array<int64_t, 3>{1005000, 2005000, 7000}));
}

TEST(TileWork, LoadStoreRoundTripIsUnchanged) {
  TileMesh t;
  t.anchor = {100.5, 200.5, 0};
  t.xyz = {-0.5f, -0.5f, 5, 0.5f, -0.5f, 5, 0.5f, 0.5f, 5, -0.5f, 0.5f, 5};
  t.indices = {0, 1, 2, 0, 2, 3};
  TileWork w = load_work(t);
  EXPECT_TRUE(unchanged(w));
  w.mesh.z[1] = 5.25;
  EXPECT_FALSE(unchanged(w));
  TileWork w2 = load_work(t);
  w2.mesh.add(100.5, 200.5, 5, 0, 0);
  EXPECT_FALSE(unchanged(w2)) << "a vertex more";
  // A boundary inserted and thinned out again: the vertex it added removed, the same triangles
  // in another order and rotation. The tile is as it was (and keeps its bytes).
  w2.removed.assign(w2.mesh.size(), 0);
  w2.removed[4] = 1;
  w2.mesh.tri = {2, 3, 0, 1, 2, 0};
  EXPECT_TRUE(unchanged(w2));
  w2.mesh.tri = {0, 2, 1, 0, 3, 2};  // (turned over: not the same surface)
  EXPECT_FALSE(unchanged(w2));
}

TEST(TileWork, AnchorsAreCheckedToOneMillimetre) {
  TileGrid g;
  g.origin_x = 0, g.origin_y = 0, g.leaf_level = 15, g.leaf_size = 64;
  const TileKey k{15, 3, 4};
  const std::array<double, 3> centre{g.center_x(k), g.center_y(k), 0};
  EXPECT_TRUE(check_anchor(g, k, centre, "f.osgb").ok());
  std::array<double, 3> off = centre;
  off[0] += 0.01;
  const Status s = check_anchor(g, k, off, "f.osgb");
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("f.osgb"), std::string::npos) << s.message();
  std::array<double, 3> nan = centre;
  nan[2] = std::nan("");
  EXPECT_FALSE(check_anchor(g, k, nan, "f.osgb").ok());
}

}  // namespace
}  // namespace r3dm::exec
