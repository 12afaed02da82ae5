#pragma once
// model in the plan and the build: a 3-D model placed in dataset coordinates, inserted into
// every tile it overlaps from the finest level up to min_level, simplified per coarser level
// (docs/edits/model.md). PlanEdit::polygons is its ground footprint.
#include <array>
#include <string>
#include <vector>

#include "runtime/ops/op_api.h"

namespace r3dm {

struct ModelOp {
  static constexpr const char* kKind = "model";
  std::string file;  // absolute path
  // Real paths of the files the model was read with (material libraries, textures): part of
  // its content, so their bytes are in the plan's hash (sorted; empty for most formats).
  std::vector<std::string> side_files;
  std::array<double, 16> placement{};       // column-major 4x4, model -> dataset coordinates
  std::array<double, 3> position{0, 0, 0};  // dataset coordinates of the anchor
  double grid_heading = 0;                  // degrees clockwise from grid north, after convergence
  bool z_from_terrain = false;
  int min_level = -1;  // coarsest level with a copy
  double simplify_ratio = 0.5, simplify_error = 0;
  bool clear = false;  // a clear_footprint flatten precedes the model (its own PlanEdit)
};

}  // namespace r3dm

R3DM_DECLARE_EDIT_OPS(ModelOp)
