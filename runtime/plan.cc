#include "runtime/plan.h"

#include "runtime/json.h"
#include "runtime/sha256.h"

namespace r3dm {

namespace {

// `for_hash`: content only (see plan_edit_text).
void edit_json(JsonWriter& j, const PlanEdit& e, bool with_tiles, int root_level,
               bool for_hash = false) {
  j.begin_object();
  j.key("id").value(e.id);
  j.key("kind").value(e.kind());
  if (!e.source.empty() && !for_hash) j.key("source").value(e.source);
  std::visit([&](const auto& op) { ops::write_json(j, e, op, for_hash); }, e.op);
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

std::vector<std::string> plan_edit_texts(const Plan& p) {
  std::vector<std::string> texts;
  texts.reserve(p.edits.size());
  for (const PlanEdit& e : p.edits) texts.push_back(plan_edit_text(e));
  return texts;
}

void hash_plan(Plan& p) {
  const std::vector<std::string> texts = plan_edit_texts(p);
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
  j.key("crs")
      .begin_object()
      .key("hcs")
      .value(p.info.hcs)
      .key("vcs")
      .value(p.info.vcs)
      .end_object();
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
