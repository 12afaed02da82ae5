#pragma once
// The plan: the intermediate representation between the compiler and the build executor, and
// the executor's only input (the runtime never reads a manifest). Everything is resolved: all
// coordinates and heights are in the dataset's CRS, every target height is computed, and every
// affected tile is named with its file and transform node. docs/plan-format.md describes it.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "runtime/dataset.h"
#include "runtime/tile_key.h"

namespace r3dm {

using PlanPoint = std::array<double, 2>;
struct PlanPolygon {
  std::vector<PlanPoint> outer;               // counter-clockwise, not closed
  std::vector<std::vector<PlanPoint>> holes;  // clockwise
};

// One resolved edit. A flatten's target is z = a*x + b*y + c (a = b = 0 unless "plane").
struct PlanEdit {
  std::string id;
  std::string kind;          // "flatten", "offset", "model"
  std::string source;        // "file:line:col" of the edit in the manifest
  std::vector<PlanPolygon> polygons;  // footprint in dataset coordinates
  double blend = 0;
  std::string mode = "both";
  std::string propagate = "direct";
  std::string height_rule;   // "value", "min", "max", "mean", "median", "plane"
  double plane_a = 0, plane_b = 0, plane_c = 0;
  size_t height_samples = 0; // terrain samples the rule was computed from
  double dz = 0;             // offset
  // model
  std::string model_file;    // absolute path
  std::array<double, 16> placement{};  // column-major 4x4, model -> dataset coordinates
  std::array<double, 3> position{0, 0, 0};  // dataset coordinates of the anchor
  double grid_heading = 0;   // degrees clockwise from grid north, after convergence
  bool z_from_terrain = false;
  int min_level = -1;
  double simplify_ratio = 0.5, simplify_error = 0;
  bool clear = false;        // a clear_footprint flatten precedes the model (its own PlanEdit)
  // influence
  std::array<double, 4> bbox{0, 0, 0, 0};  // xmin ymin xmax ymax, footprint + blend
  std::vector<std::vector<TileKey>> tiles_per_level;  // index = level - root_level, sorted
};

// The operations on one transform (a tile) inside one file, in application order.
struct PlanTile {
  TileKey key;
  std::string node;                 // "map_L_X_Y"
  std::vector<size_t> edits;        // indices into Plan::edits, in application order
  std::string hash;                 // SHA-256 of the tile's operations (hex)
};

struct PlanFile {
  TileKey key;                      // the tile that owns the file
  std::string path;                 // relative to the dataset root
  std::vector<PlanTile> tiles;      // sorted by key
};

struct Plan {
  std::string dataset;              // dataset folder as given
  DatasetInfo info;
  std::string manifest;             // manifest path
  std::string manifest_hash;        // SHA-256 of the manifest's canonical form (comments aside)
  std::vector<PlanEdit> edits;      // application order; disabled edits are absent
  std::vector<PlanFile> files;      // sorted by path
  std::string hash;                 // SHA-256 over all tile hashes
};

// The canonical text of one edit's parameters (what tile hashes are made of): content only, no
// source position, model and patch files by the SHA-256 of their bytes, not their path.
std::string plan_edit_text(const PlanEdit& e);
// Fills every tile's hash and the plan's hash from the edits' canonical texts.
void hash_plan(Plan& p);
// Stable JSON (docs/plan-format.md).
std::string plan_json(const Plan& p);

}  // namespace r3dm
