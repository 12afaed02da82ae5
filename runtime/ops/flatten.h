#pragma once
// flatten in the plan and the build: the terrain inside the footprint set to a target height
// (a plane; horizontal unless the rule is "plane"), blended across the band outside
// (docs/edits/flatten.md). A model's clear_footprint is a flatten too.
#include "runtime/ops/op_api.h"

namespace r3dm {

struct FlattenOp {
  static constexpr const char* kKind = "flatten";
  double blend = 0;  // metres outside the footprint
  FlattenMode mode = FlattenMode::kBoth;
  Propagation propagate = Propagation::kDirect;
  HeightRule rule = HeightRule::kValue;
  double a = 0, b = 0, c = 0;  // target z = a x + b y + c (a = b = 0 unless kPlane)
  size_t height_samples = 0;   // terrain samples the rule was computed from
  // The ground a model stands on (its clear_footprint): every coarse level meets it along the
  // whole outline, a step narrower than the level's samples too, so that the model's base neither
  // floats over nor sinks into a coarse level (runtime/exec/coarse_tile.cc).
  bool seats_model = false;
};

}  // namespace r3dm

R3DM_DECLARE_EDIT_OPS(FlattenOp)
