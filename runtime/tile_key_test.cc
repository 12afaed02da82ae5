#include "runtime/tile_key.h"

#include <gtest/gtest.h>

namespace r3dm {
namespace {

TEST(TileKey, ParentChildRoundTrip) {
  const TileKey k{15, 12871, 16246};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(k.child(i).parent(), k);
    EXPECT_EQ(k.child(i).child_index(), i);
    EXPECT_EQ(k.child(i).level, 16);
  }
  EXPECT_EQ(k.parent(), (TileKey{14, 6435, 8123}));
  EXPECT_EQ(k.ancestor(12), (TileKey{12, 1608, 2030}));
}

TEST(TileKey, NegativeIndicesFloor) {
  EXPECT_EQ((TileKey{3, -1, -3}).parent(), (TileKey{2, -1, -2}));
  EXPECT_EQ((TileKey{3, -1, -3}).child_index(), 1 + 2);
  EXPECT_EQ((TileKey{2, -1, -2}).child(0), (TileKey{3, -2, -4}));
}

TEST(TileKey, NameAndParse) {
  const TileKey k{15, 12871, 16246};
  EXPECT_EQ(k.name(), "map_15_12871_16246");
  EXPECT_EQ(TileKey::parse("map_15_12871_16246"), k);
  EXPECT_EQ(TileKey::parse("../../15/12871/map_15_12871_16246.osgb"), k);
  EXPECT_EQ(TileKey::parse("map_3_-1_-2"), (TileKey{3, -1, -2}));
  for (const char* bad :
       {"", "map_", "map_1_2", "map_1_2_3_4", "tile_1_2_3", "map_a_2_3", "map_1__3", "map_99_1_1"})
    EXPECT_FALSE(TileKey::parse(bad).has_value()) << bad;
}

TEST(TileGrid, BoundsAndLookup) {
  TileGrid g;  // origin 0, leaf 15, 64 m
  EXPECT_DOUBLE_EQ(g.tile_size(15), 64);
  EXPECT_DOUBLE_EQ(g.tile_size(11), 1024);
  const TileKey k = g.key_at(15, 536600.5, 6474800.0);
  EXPECT_EQ(k, (TileKey{15, 8384, 101168}));
  EXPECT_LE(g.min_x(k), 536600.5);
  EXPECT_GT(g.max_x(k), 536600.5);
  // Half-open: a point on a border belongs to the east / north tile.
  EXPECT_EQ(g.key_at(15, 64.0, 0.0).x, 1);
  EXPECT_EQ(g.key_at(15, -0.001, 0.0).x, -1);
  // Children tile the parent exactly.
  const TileKey p = k.parent();
  EXPECT_DOUBLE_EQ(g.min_x(p.child(0)), g.min_x(p));
  EXPECT_DOUBLE_EQ(g.max_x(p.child(3)), g.max_x(p));
}

}  // namespace
}  // namespace r3dm

namespace r3dm {
namespace {

TEST(TileKey, FindInDecoratedNames) {
  EXPECT_EQ(TileKey::find_in("r3dm-extract_map_15_8389_101173_map_15_8389_101173_0", 15),
            (TileKey{15, 8389, 101173}));
  EXPECT_EQ(TileKey::find_in("map_15_-3_7", 15), (TileKey{15, -3, 7}));
  EXPECT_FALSE(TileKey::find_in("map_14_1_2", 15).has_value());
  EXPECT_FALSE(TileKey::find_in("map_15_1", 15).has_value());
  EXPECT_FALSE(TileKey::find_in("terrain", 15).has_value());
}

}  // namespace
}  // namespace r3dm
