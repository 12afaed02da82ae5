#pragma once
// TileKey: the address of one quadtree tile (level, x, y) and the arithmetic on it.
// Level numbers grow towards finer tiles (R3DM's 15 is the 64 m leaf); x grows east, y north.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace r3dm {

struct TileKey {
  int level = 0;
  int64_t x = 0;
  int64_t y = 0;

  // Parent one level coarser. Contract: level > 0.
  TileKey parent() const;
  // Child i in 0..3 (i & 1 = east half, i & 2 = north half) one level finer.
  TileKey child(int i) const;
  // The ancestor at `coarser_level` (<= level).
  TileKey ancestor(int coarser_level) const;
  // Which child of its parent this key is (0..3), matching child().
  int child_index() const;
  // "map_L_X_Y", the transform node name and file stem used in R3DM databases.
  std::string name() const;
  // Parses "map_L_X_Y" (optionally with a file extension); nullopt if malformed.
  static std::optional<TileKey> parse(std::string_view name);
  // The first "map_L_X_Y" of the given level inside a longer name (exporters decorate group
  // names, e.g. OBJ's "root_map_15_1_2_0"); nullopt if there is none.
  static std::optional<TileKey> find_in(std::string_view name, int level);

  friend bool operator==(const TileKey&, const TileKey&) = default;
  friend auto operator<=>(const TileKey&, const TileKey&) = default;
};

// The quadtree's geometry: grid origin, leaf level and leaf tile side (metres).
struct TileGrid {
  double origin_x = 0.0;
  double origin_y = 0.0;
  int leaf_level = 15;
  double leaf_size = 64.0;

  // Side of a tile at `level`: leaf_size * 2^(leaf_level - level).
  double tile_size(int level) const;
  // World bounds [min, max) of a tile.
  double min_x(const TileKey& k) const { return origin_x + double(k.x) * tile_size(k.level); }
  double min_y(const TileKey& k) const { return origin_y + double(k.y) * tile_size(k.level); }
  double max_x(const TileKey& k) const { return min_x(k) + tile_size(k.level); }
  double max_y(const TileKey& k) const { return min_y(k) + tile_size(k.level); }
  double center_x(const TileKey& k) const { return min_x(k) + 0.5 * tile_size(k.level); }
  double center_y(const TileKey& k) const { return min_y(k) + 0.5 * tile_size(k.level); }
  // The tile at `level` containing the point (half-open bounds: a point on a border belongs
  // to the tile east / north of it).
  TileKey key_at(int level, double x, double y) const;
};

}  // namespace r3dm
