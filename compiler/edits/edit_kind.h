#pragma once
// An edit kind: its declared keys and its lowering from a type-checked table to the model.
// Each kind is one unit in compiler/edits/<kind>.{h,cc} (kind_api.h lists what it provides;
// CONTRIBUTING.md shows how to add one).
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
  // Semantic checks and conversion to the model (sets out.body); type errors were already
  // reported.
  void (*lower)(const SNode& edit, ValidateContext& ctx, Edit& out);
};

// Keys every edit has: id, kind, enabled, order, note.
std::vector<KeyDecl> common_edit_keys();
// The keys of the kinds that change heights inside a footprint: `blend` (the band outside it)
// and `propagate` (how coarser levels follow).
KeyDecl blend_key();
KeyDecl propagate_key();

// All kinds, in EditBody's order (the documentation's).
const std::vector<const EditKind*>& edit_kinds();
const EditKind* find_edit_kind(std::string_view name);

}  // namespace r3dm
