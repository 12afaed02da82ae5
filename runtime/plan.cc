#include "runtime/plan.h"

#include "runtime/json.h"
#include "runtime/sha256.h"

namespace r3dm {

namespace {

void polygons_json(JsonWriter& j, const std::vector<PlanPolygon>& ps) {
  j.begin_array();
  for (const PlanPolygon& p : ps) {
    j.begin_object();
    auto ring = [&](const std::vector<PlanPoint>& r) {
      j.begin_array();
      for (const PlanPoint& q : r) j.begin_array().value(q[0], 4).value(q[1], 4).end_array();
      j.end_array();
    };
    j.key("outer");
    ring(p.outer);
    j.key("holes").begin_array();
    for (const auto& h : p.holes) ring(h);
    j.end_array();
    j.end_object();
  }
  j.end_array();
}

// `for_hash`: content only (see plan_edit_text).
void edit_json(JsonWriter& j, const PlanEdit& e, bool with_tiles, int root_level, bool for_hash = false) {
  const std::string file = for_hash && !e.model_file.empty() ? "sha256:" + sha256_file(e.model_file) : e.model_file;
  j.begin_object();
  j.key("id").value(e.id);
  j.key("kind").value(e.kind);
  if (!e.source.empty() && !for_hash) j.key("source").value(e.source);
  if (e.kind != "model") {
    j.key("polygons");
    polygons_json(j, e.polygons);
    j.key("blend").value(e.blend, 4);
    j.key("propagate").value(e.propagate);
  }
  if (e.kind == "flatten") {
    j.key("mode").value(e.mode);
    j.key("height_rule").value(e.height_rule);
    j.key("target").begin_object().key("a").value(e.plane_a, 9).key("b").value(e.plane_b, 9).key("c").value(e.plane_c, 4).end_object();
    j.key("height_samples").value(e.height_samples);
  }
  if (e.kind == "offset") j.key("dz").value(e.dz, 4);
  if (e.kind == "patch") {
    j.key("patch_file").value(file);
    j.key("origin").begin_array().value(e.position[0], 4).value(e.position[1], 4).value(e.position[2], 4).end_array();
  }
  if (e.kind == "model") {
    j.key("model_file").value(file);
    j.key("position").begin_array().value(e.position[0], 4).value(e.position[1], 4).value(e.position[2], 4).end_array();
    j.key("grid_heading").value(e.grid_heading, 6);
    j.key("z_from_terrain").value(e.z_from_terrain);
    j.key("placement").begin_array();
    for (double v : e.placement) j.value(v, 9);
    j.end_array();
    j.key("min_level").value(e.min_level);
    j.key("simplify_ratio").value(e.simplify_ratio, 4);
    j.key("simplify_error").value(e.simplify_error, 4);
  }
  j.key("bbox").begin_array();
  for (double v : e.bbox) j.value(v, 4);
  j.end_array();
  if (with_tiles) {
    j.key("levels").begin_array();
    for (size_t i = 0; i < e.tiles_per_level.size(); ++i) {
      j.begin_object().key("level").value(root_level + int(i)).key("tiles").begin_array();
      for (const TileKey& k : e.tiles_per_level[i]) j.value(k.name());
      j.end_array().end_object();
    }
    j.end_array();
  }
  j.end_object();
}

}  // namespace

std::string plan_edit_text(const PlanEdit& e) {
  JsonWriter j;
  edit_json(j, e, false, 0, true);
  return j.str();
}

void hash_plan(Plan& p) {
  std::vector<std::string> texts;
  for (const PlanEdit& e : p.edits) texts.push_back(plan_edit_text(e));
  Sha256 all;
  for (PlanFile& f : p.files)
    for (PlanTile& t : f.tiles) {
      Sha256 h;
      h.update(f.path + "\n" + t.node + "\n");
      for (size_t i : t.edits) h.update(texts[i]);
      t.hash = h.hex();
      all.update(t.hash);
    }
  p.hash = all.hex();
}

std::string plan_json(const Plan& p) {
  JsonWriter j;
  j.begin_object();
  j.key("format").value("r3dm-edit plan 1");
  j.key("dataset").value(p.dataset);
  j.key("manifest").value(p.manifest);
  j.key("manifest_sha256").value(p.manifest_hash);
  j.key("plan_sha256").value(p.hash);
  j.key("crs").begin_object().key("hcs").value(p.info.hcs).key("vcs").value(p.info.vcs).end_object();
  j.key("edits").begin_array();
  for (const PlanEdit& e : p.edits) edit_json(j, e, true, p.info.root_level);
  j.end_array();
  j.key("files").begin_array();
  for (const PlanFile& f : p.files) {
    j.begin_object();
    j.key("path").value(f.path);
    j.key("transforms").begin_array();
    for (const PlanTile& t : f.tiles) {
      j.begin_object();
      j.key("node").value(t.node);
      j.key("level").value(t.key.level);
      j.key("edits").begin_array();
      for (size_t i : t.edits) j.value(p.edits[i].id);
      j.end_array();
      j.key("sha256").value(t.hash);
      j.end_object();
    }
    j.end_array();
    j.end_object();
  }
  j.end_array();
  j.end_object();
  return j.str();
}

}  // namespace r3dm
