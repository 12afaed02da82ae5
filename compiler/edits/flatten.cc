#include "compiler/edits/flatten.h"

#include <cmath>

#include "compiler/footprint.h"

namespace r3dm {

namespace {

void lower(const SNode& t, ValidateContext& ctx, Edit& e) {
  FlattenEdit& f = e.flatten;
  if (const SNode* fp = t.get("footprint"); fp && fp->is_table()) read_footprint(*fp, ctx, f.footprint);
  if (const SNode* h = t.get("height")) f.rule = height_rule(*h, ctx.length_factor, f.height);
  f.mode = ctx.string(t, "mode", "both", true);
  f.blend = ctx.length(t, "blend", 0.0, true);
  f.propagate = ctx.string(t, "propagate", "direct", true);
}

}  // namespace

const EditKind& flatten_kind() {
  static const EditKind k = [] {
    EditKind kind{"flatten", "set the terrain inside a footprint to one height", {"edit (flatten)", common_edit_keys()}, lower};
    auto& keys = kind.table.keys;
    keys.push_back({"height", KeyType::kHeight, true,
                    "target height in metres, or min/max/mean/median of the finest terrain inside, or plane (fit to the boundary)",
                    kHeightRules, -kMaxHeight, kMaxHeight});
    keys.push_back({"mode", KeyType::kChoice, false, "both (default), cut (only lower) or fill (only raise)", kModes});
    keys.push_back({"blend", KeyType::kLength, false, "width of the smooth transition band outside the footprint (default 0)", {}, 0.0, kMaxBand});
    keys.push_back({"propagate", KeyType::kChoice, false, "how coarser levels follow: direct (default), raycast, nearest, linear", kPropagations});
    keys.push_back({"footprint", KeyType::kTable, true, "the area to flatten", {}, -INFINITY, INFINITY, &footprint_decl()});
    return kind;
  }();
  return k;
}

}  // namespace r3dm
