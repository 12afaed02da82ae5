#include "runtime/plan_diff.h"

#include <set>

#include "runtime/json_read.h"
#include "runtime/sha256.h"

namespace r3dm {

std::vector<const PlanEdit*> plan_edits_of(const Plan& p, const std::string& id) {
  std::vector<const PlanEdit*> out;
  for (const PlanEdit& e : p.edits)
    if (e.id == id || e.id.rfind(id + ":", 0) == 0) out.push_back(&e);
  return out;
}

namespace {

// A JSON value as one line: numbers as written (fixed decimals), short number lists inline,
// anything longer by its size and a digest (a reviewer compares, not reads, coordinates).
std::string value_line(const JsonValue& v) {
  switch (v.type) {
    case JsonValue::Type::kNull:
      return "null";
    case JsonValue::Type::kBool:
      return v.boolean ? "true" : "false";
    case JsonValue::Type::kNumber:
      return v.text;
    case JsonValue::Type::kString:
      return "\"" + v.text + "\"";
    case JsonValue::Type::kObject:
    case JsonValue::Type::kArray:
      break;
  }
  std::string inner;
  bool flat = v.type == JsonValue::Type::kArray && v.items.size() <= 4;
  for (const JsonValue& i : v.items) {
    flat = flat && (i.type == JsonValue::Type::kNumber || i.type == JsonValue::Type::kBool);
    inner += (inner.empty() ? "" : ", ") + value_line(i);
  }
  if (flat) return "[" + inner + "]";
  for (const auto& [k, m] : v.members) inner += k + "=" + value_line(m) + ";";
  const size_t n = v.type == JsonValue::Type::kArray ? v.items.size() : v.members.size();
  return "[" + std::to_string(n) + (n == 1 ? " item" : " items") + ", " +
         sha256_hex(inner).substr(0, 8) + "]";
}

void flatten(const JsonValue& v, const std::string& prefix,
             std::map<std::string, std::string>& out) {
  if (v.type == JsonValue::Type::kObject) {
    for (const auto& [k, m] : v.members)
      if (k != "id") flatten(m, prefix + k + ".", out);
    return;
  }
  out[prefix.substr(0, prefix.size() - 1)] = value_line(v);
}

// Resolved parameters of the plan edits of one manifest edit; companions ("id:clear") under
// their suffix ("clear.blend").
std::map<std::string, std::string> parameters(const Plan* p, const std::string& id) {
  std::map<std::string, std::string> out;
  if (!p) return out;
  for (const PlanEdit* e : plan_edits_of(*p, id)) {
    auto doc = parse_json(plan_edit_text(*e));
    if (!doc.ok()) continue;
    const std::string prefix = e->id == id ? "" : e->id.substr(id.size() + 1) + ".";
    flatten(*doc, prefix, out);
  }
  return out;
}

struct Footprint {
  std::map<int, std::set<TileKey>> tiles;
  std::map<int, std::set<std::string>> files;
};

Footprint footprint_of(const Plan* p, const std::string& id) {
  Footprint f;
  if (!p) return f;
  std::set<size_t> mine;
  for (size_t i = 0; i < p->edits.size(); ++i) {
    const PlanEdit& e = p->edits[i];
    if (e.id != id && e.id.rfind(id + ":", 0) != 0) continue;
    mine.insert(i);
    for (size_t l = 0; l < e.tiles_per_level.size(); ++l)
      for (const TileKey& k : e.tiles_per_level[l]) f.tiles[k.level].insert(k);
  }
  for (const PlanFile& file : p->files)
    for (const PlanTile& t : file.tiles)
      for (size_t e : t.edits)
        if (mine.count(e)) f.files[file.key.level].insert(file.path);
  return f;
}

template <class T>
void count(const std::set<T>& a, const std::set<T>& b, size_t& added, size_t& removed) {
  for (const T& x : b) added += a.count(x) ? 0 : 1;
  for (const T& x : a) removed += b.count(x) ? 0 : 1;
}

}  // namespace

EditEffect compare_plans(const Plan* old_plan, const Plan* new_plan, const std::string& id) {
  EditEffect e;
  e.id = id;
  e.in_old = old_plan && !plan_edits_of(*old_plan, id).empty();
  e.in_new = new_plan && !plan_edits_of(*new_plan, id).empty();
  const auto a = parameters(e.in_old ? old_plan : nullptr, id);
  const auto b = parameters(e.in_new ? new_plan : nullptr, id);
  std::map<std::string, std::pair<std::string, std::string>> all;
  for (const auto& [k, v] : a) all[k].first = v;
  for (const auto& [k, v] : b) all[k].second = v;
  for (const auto& [k, v] : all)
    if (v.first != v.second) e.parameters.push_back({k, v.first, v.second});
  const Footprint fa = footprint_of(e.in_old ? old_plan : nullptr, id);
  const Footprint fb = footprint_of(e.in_new ? new_plan : nullptr, id);
  std::set<int> levels;
  for (const auto& [l, s] : fa.tiles) levels.insert(l);
  for (const auto& [l, s] : fb.tiles) levels.insert(l);
  static const std::set<TileKey> kNoTiles;
  static const std::set<std::string> kNoFiles;
  for (int l : levels) {
    LevelEffect le;
    le.level = l;
    const auto& ta = fa.tiles.count(l) ? fa.tiles.at(l) : kNoTiles;
    const auto& tb = fb.tiles.count(l) ? fb.tiles.at(l) : kNoTiles;
    const auto& sa = fa.files.count(l) ? fa.files.at(l) : kNoFiles;
    const auto& sb = fb.files.count(l) ? fb.files.at(l) : kNoFiles;
    le.tiles_old = ta.size(), le.tiles_new = tb.size();
    le.files_old = sa.size(), le.files_new = sb.size();
    count(ta, tb, le.tiles_added, le.tiles_removed);
    count(sa, sb, le.files_added, le.files_removed);
    e.files_old += sa.size(), e.files_new += sb.size();
    e.levels.push_back(le);
  }
  return e;
}

}  // namespace r3dm
