#pragma once
// patch: a sculpted extract of finest tiles, split back and propagated (docs/edits/patch.md).
#include <array>
#include <string>

#include "compiler/edits/kind_api.h"

namespace r3dm {

struct PatchEdit {
  static constexpr const char* kKind = "patch";
  static const EditKind& decl();
  std::string source;  // absolute path of the sculpted extract
  std::string source_text;
  Propagation propagate = Propagation::kRaycast;
  std::array<double, 3> origin{0, 0, 0};
  bool has_origin = false;  // else read from the file
};

}  // namespace r3dm

R3DM_DECLARE_EDIT_KIND(PatchEdit)
