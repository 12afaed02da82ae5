#include "compiler/edits/patch.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "runtime/fsutil.h"

namespace r3dm {

namespace {

void lower(const SNode& t, ValidateContext& ctx, Edit& e) {
  PatchEdit& p = e.patch;
  if (const SNode* s = t.get("source"); s && s->is_string()) {
    p.source_text = s->str;
    const std::string ext = lowercase_extension(s->str);
    if (ext != ".osgt" && ext != ".osgb" && ext != ".flt" && ext != ".obj" && ext != ".ive" && ext != ".osg")
      ctx.diags.error(s->loc, "a patch source is an edited extract: .osgt .osgb .flt .obj .ive or .osg, not '" + ext + "'");
    else if (auto f = ctx.path(t, "source", "patch file", InputKind::kModel)) {
      p.source = *f;
      if (ext == ".obj") ctx.obj_file(*s, *f);
    }
  }
  p.propagate = ctx.string(t, "propagate", "raycast");
  if (const SNode* o = t.get("origin"); o && o->items.size() == 3) {
    if (o->items[2].is_string()) ctx.diags.error(o->items[2].loc, "'origin' z must be a number (as extract printed it)");
    p.origin = {o->items[0].number, o->items[1].number, o->items[2].number};
    p.has_origin = true;
  }
}

}  // namespace

const EditKind& patch_kind() {
  static const EditKind k = [] {
    EditKind kind{"patch", "a sculpted extract of finest tiles, split back and propagated", {"edit (patch)", common_edit_keys()}, lower};
    auto& keys = kind.table.keys;
    keys.push_back({"source", KeyType::kPath, true, "the edited file made by r3dm-edit extract (.osgt .osgb .flt .obj)"});
    keys.push_back({"origin", KeyType::kPosition, false, "[x, y, z] that extract printed (default: read from the file)", {}, -kMaxHeight, kMaxHeight});
    keys.push_back({"propagate", KeyType::kChoice, false, "how coarser levels follow: raycast (default), nearest, linear",
                    {"raycast", "nearest", "linear"}});
    return kind;
  }();
  return k;
}

}  // namespace r3dm
