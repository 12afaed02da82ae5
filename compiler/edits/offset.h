#pragma once
// offset: raise or lower the terrain inside a footprint (docs/edits/offset.md).
#include "compiler/edits/kind_api.h"

namespace r3dm {

struct OffsetEdit {
  static constexpr const char* kKind = "offset";
  static const EditKind& decl();
  Footprint footprint;
  double dz = 0;
  double blend = 0;
  Propagation propagate = Propagation::kDirect;
};

}  // namespace r3dm

R3DM_DECLARE_EDIT_KIND(OffsetEdit)
