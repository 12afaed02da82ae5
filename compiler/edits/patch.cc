#include "compiler/edits/patch.h"

#include <algorithm>
#include <osg/Geode>
#include <set>
#include <sstream>

#include "compiler/edits/edit_kind.h"
#include "compiler/resolver.h"
#include "runtime/fsutil.h"
#include "runtime/patch_groups.h"

namespace r3dm {

namespace {

const KeyDecl& key(const char* name) { return PatchEdit::decl().table.key(name); }

void lower(const SNode& t, ValidateContext& ctx, Edit& e) {
  PatchEdit p;
  if (const SNode* s = t.get("source"); s && s->is_string()) {
    p.source_text = s->str;
    const std::string ext = lowercase_extension(s->str);
    if (ctx.not_a_file(t, "source", "patch file")) {
      // reported: a directory or a device has no format to name
    } else if (ext != ".osgt" && ext != ".osgb" && ext != ".flt" && ext != ".obj" &&
               ext != ".ive" && ext != ".osg")
      ctx.diags.error(s->loc,
                      "a patch source is an edited extract: .osgt .osgb .flt .obj .ive or .osg, "
                      "not '" +
                          ext + "'");
    else if (auto f = ctx.path(t, "source", "patch file", InputKind::kModel)) {
      p.source = *f;
      if (ext == ".obj") ctx.obj_file(*s, *f);
    }
  }
  p.propagate = ctx.choice<Propagation>(t, key("propagate"));
  if (const SNode* o = t.get("origin"); o && o->items.size() == 3) {
    if (o->items[2].is_string())
      ctx.diags.error(o->items[2].loc, "'origin' z must be a number (as extract printed it)");
    p.origin = {o->items[0].number, o->items[1].number, o->items[2].number};
    p.has_origin = true;
  }
  e.body = std::move(p);
}

// Every node and drawable name of an extract, and the descriptions extract wrote ("origin x y
// z", "tiles map_L_X_Y ...").
struct Names : osg::NodeVisitor {
  Names() : osg::NodeVisitor(TRAVERSE_ALL_CHILDREN) {}
  void apply(osg::Node& n) override {
    add(n);
    traverse(n);
  }
  void apply(osg::Geode& g) override {
    add(g);
    for (unsigned i = 0; i < g.getNumDrawables(); ++i) names.insert(g.getDrawable(i)->getName());
  }
  void add(osg::Node& n) {
    names.insert(n.getName());
    for (const std::string& d : n.getDescriptions()) descriptions.push_back(d);
  }
  std::set<std::string> names;
  std::vector<std::string> descriptions;
};

// The finest tiles the extract's geometry belongs to (the build's own rule, patch_input.h),
// checked against the extract's own list. Every group name is checked too: one named after a
// tile of another level, or after a tile the dataset does not have, is an error. Empty after an
// error.
std::set<TileKey> patched_tiles(Resolver& r, const Edit& ed, const PatchEdit& pa, const Names& v,
                                osg::Node& patch, const std::set<std::string>& listed) {
  const TileGrid& g = r.ds.info.grid;
  const std::string who = "patch '" + ed.id + "': ";
  bool ok = true;
  for (const std::string& n : v.names) {
    const auto k = TileKey::find_in(n, g.leaf_level);
    if (!k && TileKey::parse(n) && n.rfind("map_", 0) == 0) {
      r.diags.error(ed.loc, who + "group '" + n + "' is not a finest-level tile (level " +
                                std::to_string(g.leaf_level) + ")");
      ok = false;
    } else if (k && !r.view.exists(*k)) {
      r.diags.error(ed.loc, who + "group '" + n + "' names " + k->name() +
                                ", a tile the dataset does not have");
      ok = false;
    }
  }
  std::set<TileKey> leaves;
  for (const TileKey& k : patch_tiles(patch, g.leaf_level))
    if (r.view.exists(k)) leaves.insert(k);
  for (const std::string& t : listed)
    if (auto k = TileKey::parse(t); k && !leaves.count(*k)) {
      r.diags.error(ed.loc,
                    who + "group '" + t + "' of the extract is missing from " + pa.source_text);
      ok = false;
    }
  if (ok && leaves.empty())
    r.diags.error(ed.loc, who + pa.source_text +
                              " holds no group named after a finest-level tile (map_" +
                              std::to_string(g.leaf_level) + "_X_Y)");
  return ok ? leaves : std::set<TileKey>{};
}

// The patched squares, and the tiles of every level: each patched tile and its ancestors.
void cover(const DatasetInfo& info, const std::set<TileKey>& leaves, PlanEdit& e) {
  const TileGrid& g = info.grid;
  e.tiles_per_level.assign(size_t(g.leaf_level - info.root_level + 1), {});
  for (const TileKey& k : leaves) {
    e.polygons.push_back(PlanPolygon{{{g.min_x(k), g.min_y(k)},
                                      {g.max_x(k), g.min_y(k)},
                                      {g.max_x(k), g.max_y(k)},
                                      {g.min_x(k), g.max_y(k)}},
                                     {}});
    for (TileKey t = k; t.level >= info.root_level; t = t.parent()) {
      auto& lv = e.tiles_per_level[size_t(t.level - info.root_level)];
      if (std::find(lv.begin(), lv.end(), t) == lv.end()) lv.push_back(t);
      if (t.level == 0) break;
    }
  }
  for (auto& lv : e.tiles_per_level) std::sort(lv.begin(), lv.end());
}

}  // namespace

const EditKind& PatchEdit::decl() {
  static const EditKind k = [] {
    EditKind kind{kKind,
                  "a sculpted extract of finest tiles, split back and propagated",
                  {"edit (patch)", common_edit_keys()},
                  lower};
    auto& keys = kind.table.keys;
    keys.push_back({.name = "source",
                    .type = KeyType::kPath,
                    .required = true,
                    .doc = "the edited file made by r3dm-edit extract (.osgt .osgb .flt .obj)"});
    keys.push_back({.name = "origin",
                    .type = KeyType::kPosition,
                    .doc = "[x, y, z] that extract printed (default: read from the file)",
                    .min = -kMaxHeight,
                    .max = kMaxHeight});
    keys.push_back({.name = "propagate",
                    .type = KeyType::kChoice,
                    .doc = "how coarser levels follow: raycast (default), nearest, linear",
                    .choices = words(Propagation::kRaycast),
                    .def = word(Propagation::kRaycast)});
    return kind;
  }();
  return k;
}

GroundPoints ground(const PatchEdit&) { return {}; }

// The extract's tile groups, checked against the dataset, become the patched finest tiles;
// every ancestor follows by propagation.
bool resolve_edit(Resolver& r, const Edit& ed, const PatchEdit& pa, std::vector<PlanEdit>& out) {
  auto node = read_model(pa.source, r.model_options());
  if (!node.ok()) {
    r.diags.error(ed.loc, node.status().message());
    return false;
  }
  Names v;
  (*node)->accept(v);
  PatchOp op;
  op.file = pa.source;
  op.propagate = pa.propagate;
  std::set<std::string> listed;
  bool file_origin = false;
  for (const std::string& d : v.descriptions) {
    std::istringstream in(d);
    std::string word;
    in >> word;
    if (word == "origin") file_origin = bool(in >> op.origin[0] >> op.origin[1] >> op.origin[2]);
    if (word == "tiles")
      for (std::string t; in >> t;) listed.insert(t);
  }
  if (pa.has_origin) op.origin = pa.origin;
  if (!pa.has_origin && !file_origin) {
    r.diags.error(ed.loc, "patch '" + ed.id + "': " + pa.source_text +
                              " does not state its origin (this format drops it); add origin = "
                              "[x, y, z] as extract printed it");
    return false;
  }
  const std::set<TileKey> leaves = patched_tiles(r, ed, pa, v, **node, listed);
  if (leaves.empty()) return false;
  PlanEdit e;
  e.id = ed.id;
  e.source = Resolver::loc_text(ed.loc);
  cover(r.ds.info, leaves, e);
  Resolver::influence(e, 0);
  e.op = std::move(op);
  r.add(std::move(e), ed.loc, out);
  return true;
}

}  // namespace r3dm
