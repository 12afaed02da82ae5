#pragma once
// The R3DM dataset layout on disk (docs/dataset-format.md): dataset.xml at the root and one
// s3d descriptor beside every tile file. Reading and writing of both, plus the path rules.
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "runtime/result.h"
#include "runtime/tile_key.h"

namespace r3dm {

struct Box3 {
  std::array<double, 3> min{0, 0, 0};
  std::array<double, 3> max{0, 0, 0};
};

// dataset.xml: everything needed to address any tile without opening another file.
struct DatasetInfo {
  std::string software;  // e.g. "r3dm-edit 0.1.0"
  std::string hcs;       // horizontal CRS as PROJ understands it (EPSG code or WKT)
  std::string vcs;       // vertical CRS, or "" when unknown
  TileGrid grid;
  int root_level = 11;
  std::string format = "osgb";  // "osgb" or "ive": extension of every tile file
  std::vector<TileKey> roots;   // tiles of root_level that exist, sorted
  Box3 extent;                  // world bounds of all geometry
  int grid_cells = 64;          // synth: height samples per tile side (sets sample_spacing)
  int texture_size = 128;       // synth: texels per tile side (informational)
  double tin_error = 0.25;      // synth: TIN vertical error as a fraction of the sample spacing

  int levels() const { return grid.leaf_level - root_level + 1; }
  // Relative path of the file that holds tile `k` (k.level < leaf_level): "L/X/map_L_X_Y.ext".
  std::string file_path(const TileKey& k) const;
  // Relative path of the descriptor of the file of tile `k`: "L/X/map_L_X_Y.xml".
  std::string descriptor_path(const TileKey& k) const;
  // The file-owning tile that holds the transform of `k`: k itself above the leaf level,
  // its parent at the leaf level (leaf transforms live in their parent's file).
  TileKey file_key(const TileKey& k) const { return k.level == grid.leaf_level ? k.parent() : k; }
  // Nominal ground resolution (metres per texel) of a level's textures.
  double resolution(int level) const { return grid.tile_size(level) / texture_size; }
  // Spacing of a level's height samples (metres): what its TIN stands for, and the horizontal
  // tolerance an edit's outline is followed to there.
  double sample_spacing(int level) const { return grid.tile_size(level) / grid_cells; }
};

// One child entry of a descriptor's <lod>.
struct DescriptorLevel {
  std::string name;  // transform node name, map_L_X_Y
  std::array<double, 3> translate{0, 0, 0};
  std::array<double, 3> rotate{0, 0, 0};
  Box3 bbox;  // relative to translate
  double resolution = 0;
  std::string link;  // file holding the child transform, relative to this file
};

// The s3d descriptor of one tile file (thesis Fig. 2.3).
struct TileDescriptor {
  std::string model_link;  // the tile file's name
  std::string version;
  std::string date;
  std::string hcs, vcs;
  std::string name;  // the file's own transform node name
  std::array<double, 3> translate{0, 0, 0};
  std::array<double, 3> rotate{0, 0, 0};
  Box3 bbox;  // relative to translate
  double resolution = 0;
  std::vector<DescriptorLevel> children;
};

Status write_dataset_info(const std::filesystem::path& file, const DatasetInfo& info);
Result<DatasetInfo> read_dataset_info(const std::filesystem::path& file);
Status write_descriptor(const std::filesystem::path& file, const TileDescriptor& d);
Result<TileDescriptor> read_descriptor(const std::filesystem::path& file);

// A dataset opened from its root folder.
struct Dataset {
  std::filesystem::path root;
  DatasetInfo info;
  static Result<Dataset> open(const std::filesystem::path& root);
  std::filesystem::path file(const TileKey& k) const { return root / info.file_path(k); }
  std::filesystem::path descriptor(const TileKey& k) const {
    return root / info.descriptor_path(k);
  }
};

// Fixed-precision number formatting shared by every XML writer (reproducible bytes).
std::string format_fixed(double v, int decimals = 6);
// The same, appended to `out`.
void append_fixed(std::string& out, double v, int decimals);

}  // namespace r3dm
