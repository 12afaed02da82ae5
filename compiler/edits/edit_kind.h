#pragma once
// An edit kind: its declared keys and its lowering from a type-checked table to the model.
// Each kind lives in one file pair under compiler/edits/ (see CONTRIBUTING.md).
#include <string>
#include <string_view>
#include <vector>

#include "compiler/keys.h"
#include "compiler/manifest.h"
#include "compiler/syntax.h"
#include "compiler/validate_context.h"

namespace r3dm {

struct EditKind {
  std::string name;
  std::string summary;
  TableDecl table;  // every key an edit of this kind may have, common keys first
  // Semantic checks and conversion to the model; type errors were already reported.
  void (*lower)(const SNode& edit, ValidateContext& ctx, Edit& out);
};

// Keys every edit has: id, kind, enabled, order, note.
std::vector<KeyDecl> common_edit_keys();
// Choices shared by several kinds.
extern const std::vector<std::string> kHeightRules;    // min max mean median plane
extern const std::vector<std::string> kModes;          // both cut fill
extern const std::vector<std::string> kPropagations;   // direct raycast nearest linear

const EditKind& flatten_kind();
const EditKind& offset_kind();
const EditKind& model_kind();
const EditKind& patch_kind();

// All kinds, in documentation order.
const std::vector<const EditKind*>& edit_kinds();
const EditKind* find_edit_kind(std::string_view name);

}  // namespace r3dm
