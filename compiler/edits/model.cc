#include "compiler/edits/model.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "runtime/fsutil.h"

namespace r3dm {

namespace {

// Model formats read through osgDB plugins packaged with Debian's OpenSceneGraph.
// glTF 2.0 (.gltf, .glb) is read with tinygltf (runtime/gltf_io.h).
const std::vector<std::string> kModelFormats = {".osgb", ".osgt", ".osg", ".ive", ".obj", ".3ds", ".flt", ".dae", ".ply", ".stl", ".gltf", ".glb"};

void lower(const SNode& t, ValidateContext& ctx, Edit& e) {
  ModelEdit& m = e.model;
  if (const SNode* s = t.get("source"); s && s->is_string()) {
    m.source_text = s->str;
    const std::string ext = lowercase_extension(s->str);
    if (std::find(kModelFormats.begin(), kModelFormats.end(), ext) == kModelFormats.end()) {
      std::string list;
      for (const std::string& f : kModelFormats) list += (list.empty() ? "" : " ") + f;
      ctx.diags.error(s->loc, "model format '" + ext + "' is not read by r3dm-edit; use one of " + list);
    } else if (auto p = ctx.path(t, "source", "model file", InputKind::kModel)) {
      m.source = *p;
      if (ext == ".obj") ctx.obj_file(*s, *p);
    }
  }
  if (const SNode* p = t.get("position"); p && p->items.size() == 3) {
    m.position = {p->items[0].number, p->items[1].number, p->items[2].number * ctx.length_factor};
    m.z_terrain = p->items[2].is_string();
    if (m.z_terrain) m.position[2] = 0;
    if (!ctx.crs_valid) ctx.diags.error(p->loc, "position has no CRS: set 'crs' at the top of the manifest");
    else if (ctx.crs_geographic && (std::fabs(m.position[0]) > 180 || std::fabs(m.position[1]) > 90))
      ctx.diags.error(p->loc, "position is out of range for the geographic manifest CRS (longitude -180..180, latitude -90..90)");
    else if (!ctx.crs_geographic && (std::fabs(m.position[0]) > 1e8 || std::fabs(m.position[1]) > 1e8))
      ctx.diags.error(p->loc, "position is out of range for a projected CRS (|x|, |y| <= 1e8 m)");
  }
  m.z_offset = ctx.length(t, "z_offset", 0.0);
  m.heading = ctx.number(t, "heading", 0.0);
  m.pitch = ctx.number(t, "pitch", 0.0);
  m.roll = ctx.number(t, "roll", 0.0);
  if (const SNode* s = t.get("scale")) {
    if (s->is_number()) m.scale = {s->number, s->number, s->number};
    else if (s->items.size() == 3) m.scale = {s->items[0].number, s->items[1].number, s->items[2].number};
  }
  m.up_axis = ctx.string(t, "up_axis", lowercase_extension(m.source_text).starts_with(".gl") ? "y" : "z");
  m.anchor = ctx.string(t, "anchor", "origin");
  if (const SNode* c = t.get("clear_footprint")) {
    if (c->type == SNode::Type::kBool && c->boolean) {
      m.clear = ClearFootprint{};
    } else if (c->is_table()) {
      ClearFootprint cf;
      if (const SNode* h = c->get("height")) cf.rule = height_rule(*h, ctx.length_factor, cf.height);
      cf.mode = ctx.string(*c, "mode", "both");
      cf.blend = ctx.length(*c, "blend", 0.0);
      cf.margin = ctx.length(*c, "margin", 0.0);
      m.clear = cf;
    }
  }
  if (const SNode* l = t.get("min_level"); l && l->type == SNode::Type::kInteger) m.min_level = int(l->integer);
  if (const SNode* s = t.get("simplify"); s && s->is_table()) {
    m.simplify_ratio = ctx.number(*s, "ratio", 0.5);
    m.simplify_error = ctx.length(*s, "error", 0.0);
  }
}

}  // namespace

const TableDecl& clear_footprint_decl() {
  static const TableDecl d{
      "clear_footprint",
      {
          {"height", KeyType::kHeight, false, "height to flatten to (default min: the lowest terrain under the model)", kHeightRules, -kMaxHeight, kMaxHeight},
          {"mode", KeyType::kChoice, false, "both (default), cut or fill", kModes},
          {"blend", KeyType::kLength, false, "transition band width around the cleared area", {}, 0.0, kMaxBand},
          {"margin", KeyType::kLength, false, "grow the model's footprint by this much before clearing", {}, 0.0, kMaxBand},
      }};
  return d;
}

const TableDecl& simplify_decl() {
  static const TableDecl d{
      "simplify",
      {
          {"ratio", KeyType::kNumber, false, "triangle ratio kept per coarser level (default 0.5)", {}, 0.01, 1.0},
          {"error", KeyType::kLength, false, "simplification error in metres (default: from each level's resolution)", {}, 0.0, kMaxBand},
      }};
  return d;
}

const EditKind& model_kind() {
  static const EditKind k = [] {
    EditKind kind{"model", "insert a 3-D model at a georeferenced position", {"edit (model)", common_edit_keys()}, lower};
    auto& keys = kind.table.keys;
    keys.push_back({"source", KeyType::kPath, true, "model file: .osgb .osgt .osg .ive .obj .3ds .flt .dae .ply .stl .gltf .glb"});
    keys.push_back({"position", KeyType::kPosition, true, "[x, y, z] in the manifest CRS; z may be \"terrain\"", {}, -kMaxHeight, kMaxHeight});
    keys.push_back({"z_offset", KeyType::kLength, false, "added to z (useful with z = \"terrain\")", {}, -kMaxHeight, kMaxHeight});
    keys.push_back({"heading", KeyType::kNumber, false, "degrees clockwise from grid north", {}, -360.0, 360.0});
    keys.push_back({"pitch", KeyType::kNumber, false, "degrees, nose up positive (rotation about the model's x axis)", {}, -90.0, 90.0});
    keys.push_back({"roll", KeyType::kNumber, false, "degrees, right side down positive (rotation about the model's y axis)", {}, -180.0, 180.0});
    keys.push_back({"scale", KeyType::kScale, false, "a number or [sx, sy, sz] (default 1)", {}, kMinScale, kMaxScale});
    keys.push_back({"up_axis", KeyType::kChoice, false, "z or y (OBJ/glTF-style models); default z, y for .gltf and .glb", {"z", "y"}});
    keys.push_back({"anchor", KeyType::kChoice, false, "origin (default) or base-center of the model's bounding box", {"origin", "base-center"}});
    keys.push_back({"min_level", KeyType::kInteger, false, "coarsest level that still shows the model (default: automatic)", {}, 0.0, 30.0});
    keys.push_back({"clear_footprint", KeyType::kBoolOrTable, false, "flatten the terrain under the model first", {}, -INFINITY, INFINITY, &clear_footprint_decl()});
    keys.push_back({"simplify", KeyType::kTable, false, "simplification of the copies on coarser levels", {}, -INFINITY, INFINITY, &simplify_decl()});
    return kind;
  }();
  return k;
}

}  // namespace r3dm
