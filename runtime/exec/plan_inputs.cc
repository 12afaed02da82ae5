#include "runtime/exec/plan_inputs.h"

#include <cstring>
#include <filesystem>
#include <set>

#include "runtime/json.h"
#include "runtime/json_read.h"
#include "runtime/sha256.h"
#include "runtime/version.h"

namespace r3dm::exec {

namespace fs = std::filesystem;

PlanInputs plan_inputs(const Plan& plan, const std::map<std::string, std::string>& manifest_files,
                       const fs::path& src) {
  PlanInputs in;
  in.tool = version();
  in.manifest = plan.manifest;
  in.manifest_sha256 = plan.manifest_hash;
  in.dataset = plan.dataset;
  in.plan_sha256 = plan.hash;
  for (const auto& [written, file] : manifest_files) in.files[written] = sha256_file(file);
  // What the executor reads (runtime/exec/input_hash.cc): each rewritten file and its
  // descriptor, and the source children whose boxes and heights a coarser file takes.
  std::set<std::string> read = {"dataset.xml"};
  std::set<TileKey> planned;
  for (const PlanFile& f : plan.files) planned.insert(f.key);
  const int leaf = plan.info.grid.leaf_level;
  for (const PlanFile& f : plan.files) {
    read.insert(f.path);
    read.insert(plan.info.descriptor_path(f.key));
    if (f.key.level + 1 < leaf)
      for (int c = 0; c < 4; ++c) {
        const TileKey ck = f.key.child(c);
        if (planned.count(ck) || !fs::exists(src / plan.info.file_path(ck))) continue;
        read.insert(plan.info.file_path(ck));
        read.insert(plan.info.descriptor_path(ck));
      }
  }
  for (const std::string& rel : read) in.source[rel] = sha256_file(src / rel);
  return in;
}

namespace {

void object_of(JsonWriter& j, const std::map<std::string, std::string>& m) {
  j.begin_object();
  for (const auto& [k, v] : m) j.key(k).value(v);
  j.end_object();
}

// Nests a JSON document one level deeper (JsonWriter has no raw values).
std::string indented(const std::string& json) {
  std::string o;
  for (char c : json) {
    o += c;
    if (c == '\n') o += "  ";
  }
  while (!o.empty() && (o.back() == ' ' || o.back() == '\n')) o.pop_back();
  return o;
}

}  // namespace

std::string reviewed_plan_json(const PlanInputs& in, const Plan& plan) {
  JsonWriter j;
  j.begin_object().key("tool").value(in.tool).key("manifest").value(in.manifest);
  j.key("manifest_sha256").value(in.manifest_sha256).key("dataset").value(in.dataset);
  j.key("plan_sha256").value(in.plan_sha256).key("files");
  object_of(j, in.files);
  j.key("source");
  object_of(j, in.source);
  j.end_object();
  return "{\n  \"format\": \"r3dm-edit reviewed plan\",\n  \"version\": 1,\n  \"inputs\": " +
         indented(j.str()) + ",\n  \"plan\": " + indented(plan_json(plan)) + "\n}\n";
}

namespace {

// The text with what moves with the manifest's layout and the checkout's place, not with the
// plan, taken out: each edit's "source" (file:line:col) left empty, a model or patch file (an
// absolute path; its bytes are hashed in the inputs) down to its name, and CR line ends. Only a
// line that is exactly `"key": "value"` (and a comma) is changed, so nothing can hide behind a
// position on its line.
std::string without_places(const std::string& text) {
  std::string out;
  size_t at = 0;
  while (at < text.size()) {
    size_t end = text.find('\n', at);
    end = end == std::string::npos ? text.size() : end + 1;
    std::string line(text.data() + at, end - at);
    at = end;
    while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.pop_back();
    const size_t indent = line.find_first_not_of(' ');
    for (const char* key : {"\"source\": \"", "\"model_file\": \"", "\"patch_file\": \""}) {
      if (indent == std::string::npos || line.compare(indent, std::strlen(key), key) != 0) continue;
      const size_t v = indent + std::strlen(key);
      const size_t close = line.find('"', v);
      const std::string rest = close == std::string::npos ? "" : line.substr(close + 1);
      if (close == std::string::npos || line.find('\\', v) < close || (rest != "" && rest != ","))
        break;  // (not a plain string value alone on its line: compared as it is)
      const std::string value = line.substr(v, close - v);
      const std::string kept =
          key[1] == 's' ? "" : std::filesystem::path(value).filename().string();
      line = line.substr(0, v) + kept + "\"" + rest;
      break;
    }
    out += line + "\n";
  }
  return out;
}

}  // namespace

bool body_matches(const std::string& text, const PlanInputs& reviewed, const PlanInputs& now,
                  const Plan& plan) {
  auto doc = parse_json(text);
  if (!doc.ok()) return false;
  PlanInputs as_written = now;
  as_written.manifest = reviewed.manifest, as_written.dataset = reviewed.dataset;
  Plan shown = plan;
  shown.dataset = (*doc)["plan"]["dataset"].str();
  shown.manifest = (*doc)["plan"]["manifest"].str();
  return without_places(reviewed_plan_json(as_written, shown)) == without_places(text);
}

Result<PlanInputs> read_reviewed_plan(const std::string& text, const std::string& name) {
  auto doc = parse_json(text);
  if (!doc.ok()) return Status::input_error(name + ": not JSON (" + doc.status().message() + ")");
  if ((*doc)["format"].str() != "r3dm-edit reviewed plan" || (*doc)["version"].str() != "1")
    return Status::input_error(name +
                               ": not a reviewed plan of this version (write one with "
                               "'r3dm-edit plan MANIFEST --out PLAN.json')");
  const JsonValue& i = (*doc)["inputs"];
  PlanInputs in;
  in.tool = i["tool"].str();
  in.manifest = i["manifest"].str();
  in.manifest_sha256 = i["manifest_sha256"].str();
  in.dataset = i["dataset"].str();
  in.plan_sha256 = i["plan_sha256"].str();
  for (auto [key, into] : {std::pair{"files", &in.files}, {"source", &in.source}}) {
    for (const auto& [k, v] : i[key].members) {
      if (v.type != JsonValue::Type::kString)
        return Status::input_error(name + ": inputs." + key + "." + k + " is not a hash");
      (*into)[k] = v.str();
    }
  }
  if (in.manifest.empty() || in.manifest_sha256.empty() || in.plan_sha256.empty())
    return Status::input_error(name + ": the reviewed plan lacks its manifest or hashes");
  return in;
}

namespace {

void compare_map(const std::map<std::string, std::string>& a,
                 const std::map<std::string, std::string>& b, const std::string& what,
                 std::vector<std::string>& out) {
  for (const auto& [k, v] : a) {
    const auto it = b.find(k);
    if (it == b.end())
      out.push_back(what + " " + k + " is no longer read");
    else if (it->second != v)
      out.push_back(what + " " + k + " changed (" + (v.empty() ? "unreadable" : v.substr(0, 12)) +
                    " -> " + (it->second.empty() ? "unreadable" : it->second.substr(0, 12)) + ")");
  }
  for (const auto& [k, v] : b)
    if (!a.count(k)) out.push_back(what + " " + k + " is read now but was not reviewed");
}

}  // namespace

std::vector<std::string> changed_inputs(const PlanInputs& a, const PlanInputs& b) {
  std::vector<std::string> out;
  if (a.tool != b.tool)
    out.push_back("the tool changed (r3dm-edit " + a.tool + " -> " + b.tool + ")");
  if (a.manifest_sha256 != b.manifest_sha256)
    out.push_back("the manifest " + b.manifest + " changed (canonical content " +
                  a.manifest_sha256.substr(0, 12) + " -> " + b.manifest_sha256.substr(0, 12) + ")");
  compare_map(a.files, b.files, "input file", out);
  compare_map(a.source, b.source, "source file", out);
  if (a.plan_sha256 != b.plan_sha256 && out.empty())
    out.push_back("the resolved plan changed (" + a.plan_sha256.substr(0, 12) + " -> " +
                  b.plan_sha256.substr(0, 12) + ")");
  return out;
}

}  // namespace r3dm::exec
