#pragma once
// patch in the plan and the build: a sculpted extract whose tile groups replace finest tiles;
// coarser levels follow by propagation (docs/edits/patch.md). PlanEdit::polygons are the
// patched tiles' squares.
#include <array>
#include <string>

#include "runtime/ops/op_api.h"

namespace r3dm {

struct PatchOp {
  static constexpr const char* kKind = "patch";
  std::string file;                       // absolute path of the sculpted extract
  std::array<double, 3> origin{0, 0, 0};  // what the extract's coordinates are relative to
  Propagation propagate = Propagation::kRaycast;
};

}  // namespace r3dm

R3DM_DECLARE_EDIT_OPS(PatchOp)
