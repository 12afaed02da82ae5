#include "compiler/edits/offset.h"

#include <cmath>

#include "compiler/footprint.h"

namespace r3dm {

namespace {

void lower(const SNode& t, ValidateContext& ctx, Edit& e) {
  OffsetEdit& o = e.offset;
  if (const SNode* fp = t.get("footprint"); fp && fp->is_table()) read_footprint(*fp, ctx, o.footprint);
  o.dz = ctx.length(t, "dz", 0.0);
  if (const SNode* dz = t.get("dz"); dz && dz->is_number() && dz->number == 0)
    ctx.diags.warning(dz->loc, "dz = 0 changes nothing; remove the edit or set enabled = false");
  o.blend = ctx.length(t, "blend", 0.0, true);
  o.propagate = ctx.string(t, "propagate", "direct", true);
}

}  // namespace

const EditKind& offset_kind() {
  static const EditKind k = [] {
    EditKind kind{"offset", "raise or lower the terrain inside a footprint", {"edit (offset)", common_edit_keys()}, lower};
    auto& keys = kind.table.keys;
    keys.push_back({"dz", KeyType::kLength, true, "height change in metres (negative lowers)", {}, -kMaxHeight, kMaxHeight});
    keys.push_back({"blend", KeyType::kLength, false, "width of the smooth transition band outside the footprint (default 0)", {}, 0.0, kMaxBand});
    keys.push_back({"propagate", KeyType::kChoice, false, "how coarser levels follow: direct (default), raycast, nearest, linear", kPropagations});
    keys.push_back({"footprint", KeyType::kTable, true, "the area to move", {}, -INFINITY, INFINITY, &footprint_decl()});
    return kind;
  }();
  return k;
}

}  // namespace r3dm
