#include "compiler/edits/offset.h"

#include <cmath>

#include "compiler/edits/edit_kind.h"
#include "compiler/footprint.h"
#include "compiler/resolver.h"

namespace r3dm {

namespace {

const KeyDecl& key(const char* name) { return OffsetEdit::decl().table.key(name); }

void lower(const SNode& t, ValidateContext& ctx, Edit& e) {
  OffsetEdit o;
  if (const SNode* fp = t.get("footprint"); fp && fp->is_table())
    read_footprint(*fp, ctx, o.footprint);
  o.dz = ctx.length(t, key("dz"));
  if (const SNode* dz = t.get("dz"); dz && dz->is_number() && dz->number == 0)
    ctx.diags.warning(dz->loc, "dz = 0 changes nothing; remove the edit or set enabled = false");
  o.blend = ctx.length(t, key("blend"), true);
  o.propagate = ctx.choice<Propagation>(t, key("propagate"), true);
  e.body = std::move(o);
}

}  // namespace

const EditKind& OffsetEdit::decl() {
  static const EditKind k = [] {
    EditKind kind{kKind,
                  "raise or lower the terrain inside a footprint",
                  {"edit (offset)", common_edit_keys()},
                  lower};
    auto& keys = kind.table.keys;
    keys.push_back({.name = "dz",
                    .type = KeyType::kLength,
                    .required = true,
                    .doc = "height change in metres (negative lowers)",
                    .min = -kMaxHeight,
                    .max = kMaxHeight});
    keys.push_back(blend_key());
    keys.push_back(propagate_key());
    keys.push_back({.name = "footprint",
                    .type = KeyType::kTable,
                    .required = true,
                    .doc = "the area to move",
                    .table = &footprint_decl()});
    return kind;
  }();
  return k;
}

GroundPoints ground(const OffsetEdit& o) { return footprint_ground(o.footprint); }

bool resolve_edit(Resolver& r, const Edit& ed, const OffsetEdit& o, std::vector<PlanEdit>& out) {
  PlanEdit e;
  if (!r.footprint_edit(ed, o.footprint, o.blend, e)) return false;
  e.op = OffsetOp{.blend = o.blend, .propagate = o.propagate, .dz = o.dz};
  r.add(std::move(e), ed.loc, out);
  return true;
}

}  // namespace r3dm
