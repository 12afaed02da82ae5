#include "runtime/explain_report.h"

#include <set>

#include "runtime/bounded_read.h"
#include "runtime/json.h"
#include "runtime/json_read.h"

namespace r3dm {

namespace fs = std::filesystem;

namespace {

bool selected(const std::string& path, const JsonValue& f, const std::vector<std::string>& select,
              std::set<std::string>& used) {
  if (select.empty()) return true;
  bool yes = false;
  for (const std::string& s : select) {
    bool hit = s == path || fs::path(s).lexically_normal().generic_string() == path;
    for (const JsonValue& t : f["tiles"].items) hit = hit || t.str() == s;
    if (hit) used.insert(s), yes = true;
  }
  return yes;
}

}  // namespace

void explain_entry_json(JsonWriter& j, const std::string& path, const JsonValue& f) {
  j.key(path).begin_object().key("status").value(f["status"].str());
  for (const char* list : {"reasons", "edits", "tiles"}) {
    j.key(list).begin_array();
    for (const JsonValue& v : f[list].items) j.value(v.str());
    j.end_array();
  }
  j.end_object();
}

Result<std::string> explain_report(const fs::path& out, const std::vector<std::string>& select,
                                   bool json) {
  auto text = read_file_bounded(out / "r3dm-edit.explain.json", uint64_t(1) << 30);
  if (!text.ok())
    return Status::input_error(out.string() + ": no build explanation here (" +
                               text.status().message() + "); is it an r3dm-edit build output?");
  auto doc = parse_json(*text);
  if (!doc.ok())
    return Status::input_error((out / "r3dm-edit.explain.json").string() + ": " +
                               doc.status().message());
  std::set<std::string> used;
  std::string s;
  JsonWriter j;
  j.begin_object().key("files").begin_object();
  size_t rebuilt = 0, kept = 0;
  for (const auto& [path, f] : (*doc)["files"].members) {
    if (!selected(path, f, select, used)) continue;
    (f["status"].str() == "kept" ? kept : rebuilt) += 1;
    explain_entry_json(j, path, f);
    s += path + ": " + f["status"].str();
    std::string edits;
    for (const JsonValue& e : f["edits"].items) edits += (edits.empty() ? "" : ", ") + e.str();
    s += edits.empty() ? "\n" : "  (edits: " + edits + ")\n";
    for (const JsonValue& r : f["reasons"].items) s += "  " + r.str() + "\n";
  }
  j.end_object().key("dropped").begin_array();
  for (const JsonValue& d : (*doc)["dropped"].items) {
    if (select.empty()) s += d.str() + ": no longer edited, taken from the source\n";
    j.value(d.str());
  }
  j.end_array().end_object();
  for (const std::string& sel : select)
    if (!used.count(sel)) {
      std::string some;
      for (const auto& [path, f] : (*doc)["files"].members)
        if (some.size() < 200) some += (some.empty() ? "" : ", ") + path;
      return Status::input_error(
          "'" + sel + "' is neither a file nor a tile this build rewrote or kept; files: " + some);
    }
  if (json) return j.str() + "\n";
  return s + std::to_string(rebuilt) + " rebuilt, " + std::to_string(kept) + " kept\n";
}

}  // namespace r3dm
