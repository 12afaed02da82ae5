#pragma once
// compare: what differs between two datasets (two builds, or a source and a build), level by
// level: files present in one only or with other bytes, the tiles (transforms) whose geometry
// differs, their vertex and triangle counts on each side, and the largest |dz| of each tile's
// terrain (heights compared on a lattice of the level's sample spacing).
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "runtime/result.h"
#include "runtime/tile_key.h"

namespace r3dm {

struct TileDifference {
  TileKey key;
  bool in_a = false, in_b = false;
  size_t vertices_a = 0, vertices_b = 0, triangles_a = 0, triangles_b = 0;  // every drawable
  double max_abs_dz = 0;  // terrain, where both have it
};

struct LevelComparison {
  int level = 0;  // -1: files outside the tile folders (dataset.xml, root.osgb, ...)
  size_t files_a = 0, files_b = 0, only_a = 0, only_b = 0, differ = 0;
  std::vector<std::string> differing_files;  // sorted: only in A, only in B, or other bytes
  std::vector<TileDifference> tiles;         // tiles of the differing tile files, sorted by key
  size_t vertices_a = 0, vertices_b = 0, triangles_a = 0, triangles_b = 0;  // over those tiles
  double max_abs_dz = 0;
};

struct DatasetComparison {
  std::string a, b;
  std::vector<LevelComparison> levels;  // -1 first, then root to finest
  bool same() const;
};

// Compares the datasets at `a` and `b` (both must open as datasets). Reads only what differs by
// size or bytes: two builds that share most files cost little.
Result<DatasetComparison> compare_datasets(const std::filesystem::path& a,
                                           const std::filesystem::path& b);

std::string comparison_text(const DatasetComparison& c);
std::string comparison_json(const DatasetComparison& c);

}  // namespace r3dm
