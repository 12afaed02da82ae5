#include "runtime/exec/explain.h"

#include <algorithm>

#include "runtime/json.h"
#include "runtime/json_read.h"

namespace r3dm::exec {

namespace {

bool same(const JsonValue& a, const JsonValue& b) {
  if (a.type != b.type || a.text != b.text || a.boolean != b.boolean ||
      a.items.size() != b.items.size() || a.members.size() != b.members.size())
    return false;
  for (size_t i = 0; i < a.items.size(); ++i)
    if (!same(a.items[i], b.items[i])) return false;
  for (const auto& [k, v] : a.members)
    if (!b.members.count(k) || !same(v, b.members.at(k))) return false;
  return true;
}

bool scalar(const JsonValue& v) {
  return v.type != JsonValue::Type::kArray && v.type != JsonValue::Type::kObject;
}
std::string shown(const JsonValue& v) {
  if (v.type == JsonValue::Type::kBool) return v.boolean ? "true" : "false";
  if (v.type == JsonValue::Type::kNull) return "null";
  return v.text;
}

using Pairs = std::vector<std::pair<std::string, std::string>>;

// The edits' part of the reasons: added, removed, modified (key by key), reordered.
void op_reasons(const Pairs& was, const Pairs& now, const PreviousBuild& prev, const Plan& plan,
                std::vector<std::string>& out) {
  std::map<std::string, std::string> a(was.begin(), was.end()), b(now.begin(), now.end());
  for (const auto& [id, h] : now)
    if (!a.count(id)) out.push_back("edit '" + id + "' added");
  for (const auto& [id, h] : was)
    if (!b.count(id)) out.push_back("edit '" + id + "' removed");
  for (const auto& [id, h] : now) {
    if (!a.count(id) || a[id] == h) continue;
    std::string text;
    for (const PlanEdit& e : plan.edits)
      if (e.id == id) text = plan_edit_text(e);
    auto old = prev.edits.find(id);
    out.push_back("edit '" + id + "' modified" +
                  (old == prev.edits.end() ? "" : ": " + edit_change(old->second, text)));
  }
  std::vector<std::string> order_a, order_b;
  for (const auto& [id, h] : was)
    if (b.count(id)) order_a.push_back(id);
  for (const auto& [id, h] : now)
    if (a.count(id)) order_b.push_back(id);
  if (order_a != order_b) out.push_back("edits reordered");
}

std::vector<std::string> reasons(const FileInputs& now, const FileRecord* was,
                                 const PreviousBuild& prev, const Plan& plan) {
  if (!prev.present) return {prev.absent_because};
  if (!was) return {"not in the previous build"};
  std::vector<std::string> r;
  if (was->inputs.tool != now.tool)
    r.push_back("r3dm-edit version changed (" + was->inputs.tool + " -> " + now.tool + ")");
  if (was->inputs.dataset != now.dataset) r.push_back("the source dataset.xml changed");
  if (was->inputs.source != now.source) r.push_back("the source tile file changed");
  if (was->inputs.descriptor != now.descriptor) r.push_back("the source descriptor changed");
  op_reasons(was->inputs.ops, now.ops, prev, plan, r);
  std::map<std::string, std::string> pa(was->inputs.propagation.begin(),
                                        was->inputs.propagation.end());
  for (const auto& [id, h] : now.propagation)
    if (pa.count(id) && pa[id] != h)
      r.push_back("the finest tiles that edit '" + id + "' propagates from changed");
  std::map<std::string, std::string> ca(was->inputs.children.begin(), was->inputs.children.end());
  for (const auto& [path, h] : now.children)
    if (!ca.count(path) || ca[path] != h) r.push_back("child file " + path + " changed");
  if (r.empty() && was->inputs.hash == now.hash)
    r.push_back("the previous output was modified or is missing");
  if (r.empty()) r.push_back("its inputs changed");
  return r;
}

}  // namespace

std::string edit_change(const std::string& before, const std::string& after) {
  auto a = parse_json(before), b = parse_json(after);
  if (!a.ok() || !b.ok()) return "changed";
  std::vector<std::string> parts;
  for (const auto& [k, v] : b->members) {
    if (k == "bbox") continue;  // follows from the rest
    const JsonValue& old = (*a)[k];
    if (!a->members.count(k))
      parts.push_back(k + " added");
    else if (!same(old, v))
      parts.push_back(scalar(old) && scalar(v) ? k + " " + shown(old) + " -> " + shown(v)
                                               : k + " changed");
  }
  for (const auto& [k, v] : a->members)
    if (!b->members.count(k)) parts.push_back(k + " removed");
  std::string s;
  for (const std::string& p : parts) s += (s.empty() ? "" : ", ") + p;
  return s.empty() ? "changed" : s;
}

std::string explain_json(const Plan& plan, const std::map<std::string, FileInputs>& inputs,
                         const PreviousBuild& prev, const std::set<std::string>& kept,
                         const std::set<std::string>& elsewhere) {
  JsonWriter j;
  j.begin_object().key("files").begin_object();
  for (const PlanFile& f : plan.files) {
    if (elsewhere.count(f.path)) continue;
    const FileInputs& in = inputs.at(f.path);
    auto was = prev.files.find(f.path);
    const bool keep = kept.count(f.path) > 0;
    j.key(f.path)
        .begin_object()
        .key("status")
        .value(keep ? "kept" : "rebuilt")
        .key("reasons")
        .begin_array();
    for (const std::string& r :
         keep ? std::vector<std::string>{"inputs unchanged"}
              : reasons(in, was == prev.files.end() ? nullptr : &was->second, prev, plan))
      j.value(r);
    j.end_array().key("edits").begin_array();
    for (const auto& [id, h] : in.ops) j.value(id);
    j.end_array().key("tiles").begin_array();
    for (const PlanTile& t : f.tiles) j.value(t.node);
    j.end_array().end_object();
  }
  j.end_object().key("dropped").begin_array();
  for (const auto& [path, r] : prev.files)
    if (!inputs.count(path)) j.value(path);
  j.end_array().end_object();
  return j.str() + "\n";
}

}  // namespace r3dm::exec
