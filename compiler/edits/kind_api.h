#pragma once
// What every edit kind's compiler unit (compiler/edits/<kind>.h) provides, as overloads on its
// manifest type XEdit; validation and the resolver reach them through EditBody (manifest.h) and
// std::visit, so a kind that lacks one does not compile:
//
//   static constexpr const char* XEdit::kKind;   // the manifest's `kind = "..."`
//   static const EditKind& XEdit::decl();        // its keys (with defaults) and its lowering
//   // The plan edits it resolves to (a model with clear_footprint makes two); false after an
//   // error was reported.
//   bool resolve_edit(Resolver& r, const Edit& ed, const XEdit& x, std::vector<PlanEdit>& out);
//   // Where it is on the ground, for coverage checks and hints.
//   GroundPoints ground(const XEdit& x);
#include <vector>

#include "compiler/footprint_model.h"
#include "runtime/edit_enums.h"

namespace r3dm {

struct Edit;
struct EditKind;
struct PlanEdit;
struct Resolver;

}  // namespace r3dm

// Declares the kind_api functions for one manifest type.
#define R3DM_DECLARE_EDIT_KIND(XEdit)                                                         \
  namespace r3dm {                                                                            \
  bool resolve_edit(Resolver& r, const Edit& ed, const XEdit& x, std::vector<PlanEdit>& out); \
  GroundPoints ground(const XEdit& x);                                                        \
  }
