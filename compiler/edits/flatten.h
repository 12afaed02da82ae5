#pragma once
// flatten: set the terrain inside a footprint to one height (docs/edits/flatten.md).
#include "compiler/edits/kind_api.h"

namespace r3dm {

struct FlattenEdit {
  static constexpr const char* kKind = "flatten";
  static const EditKind& decl();
  Footprint footprint;
  HeightRule rule = HeightRule::kValue;
  double height = 0;  // metres, kValue only
  FlattenMode mode = FlattenMode::kBoth;
  double blend = 0;
  Propagation propagate = Propagation::kDirect;
};

}  // namespace r3dm

R3DM_DECLARE_EDIT_KIND(FlattenEdit)
