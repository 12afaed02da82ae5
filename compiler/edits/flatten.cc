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
    keys.push_back({.name = "blend",
                    .type = KeyType::kLength,
                    .doc = "width of the smooth transition band outside the footprint (default 0)",
                    .min = 0.0,
                    .max = kMaxBand,
                    .def = 0.0});
    keys.push_back({.name = "propagate",
                    .type = KeyType::kChoice,
                    .doc = "how coarser levels follow: direct (default), raycast, nearest, linear",
                    .choices = words<Propagation>(),
                    .def = word(Propagation::kDirect)});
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
  e.id = ed.id;
  e.source = Resolver::loc_text(ed.loc);
  if (!r.transform_polygons(f.footprint, e.polygons, ed.loc) || e.polygons.empty()) return false;
  FlattenOp op;
  op.blend = f.blend;
  op.mode = f.mode;
  op.propagate = f.propagate;
  Resolver::influence(e, op.blend);
  const GroundPoints where = ground(f);
  if (!r.tiles(e, op.blend, r.ds.info.root_level, ed.loc, "edit", &where)) return false;
  if (!r.target(e, op, f.rule, f.height, ed.loc)) return false;
  e.op = op;
  r.add(std::move(e), ed.loc, out);
  return true;
}

}  // namespace r3dm
