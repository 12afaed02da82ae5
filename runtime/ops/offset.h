#pragma once
// offset in the plan and the build: the terrain inside the footprint raised or lowered by dz,
// blended across the band outside (docs/edits/offset.md).
#include "runtime/ops/op_api.h"

namespace r3dm {

struct OffsetOp {
  static constexpr const char* kKind = "offset";
  double blend = 0;  // metres outside the footprint
  Propagation propagate = Propagation::kDirect;
  double dz = 0;  // metres
};

}  // namespace r3dm

R3DM_DECLARE_EDIT_OPS(OffsetOp)
