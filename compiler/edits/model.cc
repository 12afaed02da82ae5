#include "compiler/edits/model.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "compiler/edits/edit_kind.h"
#include "runtime/fsutil.h"
#include "runtime/model_io.h"
#include "runtime/ply_check.h"

namespace r3dm {

namespace {

const KeyDecl& key(const char* name) { return ModelEdit::decl().table.key(name); }

void lower_source(const SNode& t, ValidateContext& ctx, ModelEdit& m) {
  const SNode* s = t.get("source");
  if (!s || !s->is_string()) return;
  m.source_text = s->str;
  if (ctx.not_a_file(t, "source", "model file")) return;
  const std::string ext = lowercase_extension(s->str);
  const std::vector<std::string>& formats = model_formats();
  if (std::find(formats.begin(), formats.end(), ext) == formats.end()) {
    std::string list;
    for (const std::string& f : formats) list += (list.empty() ? "" : " ") + f;
    ctx.diags.error(s->loc,
                    "model format '" + ext + "' is not read by r3dm-edit; use one of " + list);
  } else if (auto p = ctx.path(t, "source", "model file", InputKind::kModel)) {
    m.source = *p;
    std::error_code ec;
    if (std::filesystem::file_size(*p, ec) == 0 && !ec)
      return ctx.diags.error(s->loc, "the model file " + s->str + " is empty (0 bytes)");
    if (ext == ".obj") ctx.obj_file(*s, *p);
    if (ext == ".ply")  // its body too: osgdb_ply trusts every count and index in it
      if (Status c = check_ply_file(*p); !c.ok()) ctx.diags.error(s->loc, c.message());
  }
}

void lower_position(const SNode& t, ValidateContext& ctx, ModelEdit& m) {
  const SNode* p = t.get("position");
  if (!p || p->items.size() != 3) return;
  m.position = {p->items[0].number, p->items[1].number, p->items[2].number * ctx.length_factor};
  m.z_terrain = p->items[2].is_string();
  if (m.z_terrain) m.position[2] = 0;
  if (!ctx.crs_valid)
    ctx.diags.error(p->loc, "position has no CRS: set 'crs' at the top of the manifest");
  else if (ctx.crs_geographic && (std::fabs(m.position[0]) > 180 || std::fabs(m.position[1]) > 90))
    ctx.diags.error(p->loc,
                    "position is out of range for the geographic manifest CRS (longitude "
                    "-180..180, latitude -90..90)");
  else if (!ctx.crs_geographic &&
           (std::fabs(m.position[0]) > 1e8 || std::fabs(m.position[1]) > 1e8))
    ctx.diags.error(p->loc, "position is out of range for a projected CRS (|x|, |y| <= 1e8 m)");
}

void lower_clear(const SNode& c, ValidateContext& ctx, ModelEdit& m) {
  if (c.type == SNode::Type::kBool && c.boolean) {
    m.clear = ClearFootprint{};
  } else if (c.is_table()) {
    const TableDecl& d = clear_footprint_decl();
    ClearFootprint cf;
    if (const SNode* h = c.get("height")) {
      cf.rule = height_rule(*h, ctx.length_factor, cf.height);
      cf.height_given = true;
    }
    cf.mode = ctx.choice<FlattenMode>(c, d.key("mode"));
    cf.blend = ctx.length(c, d.key("blend"));
    cf.margin = ctx.length(c, d.key("margin"));
    m.clear = cf;
  }
}

void lower(const SNode& t, ValidateContext& ctx, Edit& e) {
  ModelEdit m;
  lower_source(t, ctx, m);
  lower_position(t, ctx, m);
  m.z_offset = ctx.length(t, key("z_offset"));
  m.heading = ctx.number(t, key("heading"));
  m.pitch = ctx.number(t, key("pitch"));
  m.roll = ctx.number(t, key("roll"));
  if (const SNode* s = t.get("scale")) {
    if (s->is_number())
      m.scale = {s->number, s->number, s->number};
    else if (s->items.size() == 3)
      m.scale = {s->items[0].number, s->items[1].number, s->items[2].number};
  }
  const bool gltf = lowercase_extension(m.source_text).starts_with(".gl");
  m.up_axis = ctx.choice<UpAxis>(t, key("up_axis"), gltf ? UpAxis::kY : UpAxis::kZ);
  m.anchor = ctx.choice<Anchor>(t, key("anchor"));
  if (const SNode* c = t.get("clear_footprint")) lower_clear(*c, ctx, m);
  if (const SNode* l = t.get("min_level"); l && l->type == SNode::Type::kInteger)
    m.min_level = int(l->integer);
  // Without a simplify table, its keys' defaults (an empty table has none of them).
  static const SNode kNone;
  const SNode* s = t.get("simplify");
  const SNode& simplify = s && s->is_table() ? *s : kNone;
  m.simplify_ratio = ctx.number(simplify, simplify_decl().key("ratio"));
  m.simplify_error = ctx.length(simplify, simplify_decl().key("error"));
  e.body = std::move(m);
}

}  // namespace

const TableDecl& clear_footprint_decl() {
  static const TableDecl d{
      "clear_footprint",
      {
          {.name = "height",
           .type = KeyType::kHeight,
           .doc = "height to flatten to (default: the model's base with an explicit z; min, the "
                  "lowest terrain under the model, with z = \"terrain\")",
           .choices = words(HeightRule::kMin),
           .min = -kMaxHeight,
           .max = kMaxHeight},
          {.name = "mode",
           .type = KeyType::kChoice,
           .doc = "both (default), cut or fill",
           .choices = words<FlattenMode>(),
           .def = word(FlattenMode::kBoth)},
          {.name = "blend",
           .type = KeyType::kLength,
           .doc = "transition band width around the cleared area",
           .min = 0.0,
           .max = kMaxBand,
           .def = 0.0},
          {.name = "margin",
           .type = KeyType::kLength,
           .doc = "grow the model's footprint by this much before clearing",
           .min = 0.0,
           .max = kMaxBand,
           .def = 0.0},
      }};
  return d;
}

const TableDecl& simplify_decl() {
  static const TableDecl d{
      "simplify",
      {
          {.name = "ratio",
           .type = KeyType::kNumber,
           .doc = "triangle ratio kept per coarser level (default 0.5)",
           .min = 0.01,
           .max = 1.0,
           .def = 0.5},
          {.name = "error",
           .type = KeyType::kLength,
           .doc = "simplification error in metres (default: from each level's resolution)",
           .min = 0.0,
           .max = kMaxBand},
      }};
  return d;
}

std::vector<KeyDecl> model_keys() {
  return {
      {.name = "source",
       .type = KeyType::kPath,
       .required = true,
       .doc = "model file: .osgb .osgt .osg .ive .obj .3ds .flt .dae .ply .stl .gltf .glb"},
      {.name = "position",
       .type = KeyType::kPosition,
       .required = true,
       .doc = "[x, y, z] in the manifest CRS; z may be \"terrain\"",
       .min = -kMaxHeight,
       .max = kMaxHeight},
      {.name = "z_offset",
       .type = KeyType::kLength,
       .doc = "added to z (useful with z = \"terrain\")",
       .min = -kMaxHeight,
       .max = kMaxHeight,
       .def = 0.0},
      {.name = "heading",
       .type = KeyType::kNumber,
       .doc = "degrees clockwise from grid north that the model's +x points; default 90: as "
              "modelled (+x east)",
       .min = -360.0,
       .max = 360.0,
       .def = 90.0},
      {.name = "pitch",
       .type = KeyType::kNumber,
       .doc = "degrees, nose up positive (rotation about the model's x axis)",
       .min = -90.0,
       .max = 90.0,
       .def = 0.0},
      {.name = "roll",
       .type = KeyType::kNumber,
       .doc = "degrees, right side down positive (rotation about the model's y axis)",
       .min = -180.0,
       .max = 180.0,
       .def = 0.0},
      {.name = "scale",
       .type = KeyType::kScale,
       .doc = "a number or [sx, sy, sz] (default 1)",
       .min = kMinScale,
       .max = kMaxScale,
       .def = 1.0},
      {.name = "up_axis",
       .type = KeyType::kChoice,
       .doc = "z or y (OBJ/glTF-style models); default z, y for .gltf and .glb",
       .choices = words<UpAxis>()},
      {.name = "anchor",
       .type = KeyType::kChoice,
       .doc = "origin (default) or base-center of the model's bounding box",
       .choices = words<Anchor>(),
       .def = word(Anchor::kOrigin)},
      {.name = "min_level",
       .type = KeyType::kInteger,
       .doc = "coarsest level that still shows the model (default: automatic)",
       .min = 0.0,
       .max = 30.0},
      {.name = "clear_footprint",
       .type = KeyType::kBoolOrTable,
       .doc = "flatten the terrain under the model first",
       .table = &clear_footprint_decl(),
       .def = false},
      {.name = "simplify",
       .type = KeyType::kTable,
       .doc = "simplification of the copies on coarser levels",
       .table = &simplify_decl()},
  };
}

const EditKind& ModelEdit::decl() {
  static const EditKind k = [] {
    EditKind kind{kKind,
                  "insert a 3-D model at a georeferenced position",
                  {"edit (model)", common_edit_keys()},
                  lower};
    for (KeyDecl& d : model_keys()) kind.table.keys.push_back(std::move(d));
    return kind;
  }();
  return k;
}

GroundPoints ground(const ModelEdit& m) { return {"", {{m.position[0], m.position[1]}}}; }

}  // namespace r3dm
