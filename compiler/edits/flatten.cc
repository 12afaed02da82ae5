#include "compiler/edits/flatten.h"

#include <cmath>

#include "compiler/edits/edit_kind.h"
#include "compiler/footprint.h"
#include "compiler/resolver.h"

namespace r3dm {

namespace {

const KeyDecl& key(const char* name) { return FlattenEdit::decl().table.key(name); }

void lower(const SNode& t, ValidateContext& ctx, Edit& e) {
  FlattenEdit f;
  if (const SNode* fp = t.get("footprint"); fp && fp->is_table())
    read_footprint(*fp, ctx, f.footprint);
  if (const SNode* h = t.get("height")) f.rule = height_rule(*h, ctx.length_factor, f.height);
  f.mode = ctx.choice<FlattenMode>(t, key("mode"), true);
  f.blend = ctx.length(t, key("blend"), true);
  f.propagate = ctx.choice<Propagation>(t, key("propagate"), true);
  e.body = std::move(f);
}

}  // namespace

const EditKind& FlattenEdit::decl() {
  static const EditKind k = [] {
    EditKind kind{kKind,
                  "set the terrain inside a footprint to one height",
                  {"edit (flatten)", common_edit_keys()},
                  lower};
    auto& keys = kind.table.keys;
    keys.push_back({.name = "height",
                    .type = KeyType::kHeight,
                    .required = true,
                    .doc = "target height in metres, or min/max/mean/median of the finest terrain "
                           "inside, or plane (fit to the boundary)",
                    .choices = words(HeightRule::kMin),
                    .min = -kMaxHeight,
                    .max = kMaxHeight});
    keys.push_back({.name = "mode",
                    .type = KeyType::kChoice,
                    .doc = "both (default), cut (only lower) or fill (only raise)",
                    .choices = words<FlattenMode>(),
                    .def = word(FlattenMode::kBoth)});
    keys.push_back(blend_key());
    keys.push_back(propagate_key());
    keys.push_back({.name = "footprint",
                    .type = KeyType::kTable,
                    .required = true,
                    .doc = "the area to flatten",
                    .table = &footprint_decl()});
    return kind;
  }();
  return k;
}

GroundPoints ground(const FlattenEdit& f) { return footprint_ground(f.footprint); }

bool resolve_edit(Resolver& r, const Edit& ed, const FlattenEdit& f, std::vector<PlanEdit>& out) {
  PlanEdit e;
  if (!r.footprint_edit(ed, f.footprint, f.blend, e)) return false;
  FlattenOp op{.blend = f.blend, .mode = f.mode, .propagate = f.propagate};
  if (!r.target(e, op, f.rule, f.height, ed.loc)) return false;
  e.op = op;
  r.add(std::move(e), ed.loc, out);
  return true;
}

}  // namespace r3dm
