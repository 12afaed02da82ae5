#pragma once
// The plan: the intermediate representation between the compiler and the build executor, and
// the executor's only input (the runtime never reads a manifest). Everything is resolved: all
// coordinates and heights are in the dataset's CRS, every target height is computed, and every
// affected tile is named with its file and transform node. docs/plan-format.md describes it.
#include <array>
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "runtime/dataset.h"
#include "runtime/ops/flatten.h"
#include "runtime/ops/model.h"
#include "runtime/ops/offset.h"
#include "runtime/ops/patch.h"
#include "runtime/tile_key.h"

namespace r3dm {

using PlanPoint = std::array<double, 2>;
struct PlanPolygon {
  std::vector<PlanPoint> outer;               // counter-clockwise, not closed
  std::vector<std::vector<PlanPoint>> holes;  // clockwise
};

// One resolved edit: what every kind has (its name, where it was written, the ground it covers,
// the tiles it touches) and its kind's own parameters. A kind is registered by adding its op type
// to EditOp (its runtime unit is runtime/ops/<kind>.{h,cc}; CONTRIBUTING.md, "Adding an edit
// kind").
using EditOp = std::variant<FlattenOp, OffsetOp, ModelOp, PatchOp>;

struct PlanEdit {
  std::string id;
  std::string source;                      // "file:line:col" of the edit in the manifest
  std::vector<PlanPolygon> polygons;       // the ground it covers, in dataset coordinates
  std::array<double, 4> bbox{0, 0, 0, 0};  // xmin ymin xmax ymax of polygons + reach
  std::vector<std::vector<TileKey>> tiles_per_level;  // index = level - root_level, sorted
  EditOp op;

  const char* kind() const {
    return std::visit([](const auto& o) { return o.kKind; }, op);
  }
  template <class Op>
  const Op* as() const {
    return std::get_if<Op>(&op);
  }
};

// Whether the edit's coarser levels follow its finest level's change (ops::reads_finest).
inline bool reads_finest(const PlanEdit& e) {
  return std::visit([](const auto& op) { return ops::reads_finest(op); }, e.op);
}

// The operations on one transform (a tile) inside one file, in application order.
struct PlanTile {
  TileKey key;
  std::string node;           // "map_L_X_Y"
  std::vector<size_t> edits;  // indices into Plan::edits, in application order
  std::string hash;           // SHA-256 of the tile's operations (hex)
};

struct PlanFile {
  TileKey key;                  // the tile that owns the file
  std::string path;             // relative to the dataset root
  std::vector<PlanTile> tiles;  // sorted by key
};

struct Plan {
  std::string dataset;  // dataset folder as given
  DatasetInfo info;
  std::string manifest;         // manifest path
  std::string manifest_hash;    // SHA-256 of the manifest's canonical form (comments aside)
  std::vector<PlanEdit> edits;  // application order; disabled edits are absent
  std::vector<PlanFile> files;  // sorted by path
  std::string hash;             // SHA-256 over all tile hashes
};

// The canonical text of one edit's parameters (what tile hashes are made of): content only, no
// source position, model and patch files by the SHA-256 of their bytes, not their path.
std::string plan_edit_text(const PlanEdit& e);
// Every edit's text, in plan order (a build formats them once and hashes and records them).
std::vector<std::string> plan_edit_texts(const Plan& p);
// Fills every tile's hash and the plan's hash from the edits' canonical texts.
void hash_plan(Plan& p);
// Stable JSON (docs/plan-format.md).
std::string plan_json(const Plan& p);

}  // namespace r3dm
