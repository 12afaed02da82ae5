#include "runtime/exec/build_record.h"

#include <cstdio>
#include <cstdlib>

#include "runtime/bounded_read.h"
#include "runtime/json.h"
#include "runtime/sha256.h"

namespace r3dm::exec {

namespace fs = std::filesystem;

namespace {

// Doubles as C99 hex floats: exact, and independent of the locale.
std::string hex(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%a", v);
  return b;
}
double unhex(const JsonValue& v) { return std::strtod(v.str().c_str(), nullptr); }

void pairs(JsonWriter& j, const std::vector<std::pair<std::string, std::string>>& ps) {
  j.begin_array();
  for (const auto& [a, b] : ps) j.begin_array().value(a).value(b).end_array();
  j.end_array();
}
std::vector<std::pair<std::string, std::string>> read_pairs(const JsonValue& v) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const JsonValue& p : v.items)
    if (p.items.size() == 2) out.push_back({p.items[0].str(), p.items[1].str()});
  return out;
}

}  // namespace

FileRecord read_record(const JsonValue& f) {
  FileRecord r;
  FileInputs& in = r.inputs;
  in.hash = f["inputs"].str(), in.tool = f["tool"].str(), in.dataset = f["dataset"].str();
  in.source = f["source"].str(), in.descriptor = f["descriptor"].str();
  in.ops = read_pairs(f["ops"]), in.propagation = read_pairs(f["propagation"]),
  in.children = read_pairs(f["children"]);
  r.out = f["out"].str(), r.descriptor_out = f["descriptor_out"].str();
  if (f["z"].items.size() == 2) r.zlo = unhex(f["z"].items[0]), r.zhi = unhex(f["z"].items[1]);
  if (f["xy"].items.size() == 4)
    for (size_t i = 0; i < 4; ++i) r.xy[i] = unhex(f["xy"].items[i]);
  for (const auto& [name, b] : f["boxes"].members) {
    auto k = TileKey::parse(name);
    if (!k || b.items.size() != 6) continue;
    Box3 box;
    for (size_t i = 0; i < 3; ++i)
      box.min[i] = unhex(b.items[i]), box.max[i] = unhex(b.items[3 + i]);
    r.boxes[*k] = box;
  }
  return r;
}

void write_records(JsonWriter& j, const std::map<std::string, FileRecord>& files,
                   const std::map<std::string, std::string>& edits) {
  j.key("edits").begin_object();
  for (const auto& [id, text] : edits) j.key(id).value(text);
  j.end_object();
  j.key("files").begin_object();
  for (const auto& [path, r] : files) {
    const FileInputs& in = r.inputs;
    j.key(path).begin_object();
    j.key("inputs")
        .value(in.hash)
        .key("out")
        .value(r.out)
        .key("descriptor_out")
        .value(r.descriptor_out);
    j.key("tool")
        .value(in.tool)
        .key("dataset")
        .value(in.dataset)
        .key("source")
        .value(in.source)
        .key("descriptor")
        .value(in.descriptor);
    j.key("ops");
    pairs(j, in.ops);
    j.key("propagation");
    pairs(j, in.propagation);
    j.key("children");
    pairs(j, in.children);
    j.key("z").begin_array().value(hex(r.zlo)).value(hex(r.zhi)).end_array();
    j.key("xy").begin_array();
    for (double v : r.xy) j.value(hex(v));
    j.end_array();
    j.key("boxes").begin_object();
    for (const auto& [k, b] : r.boxes) {
      j.key(k.name()).begin_array();
      for (double v : {b.min[0], b.min[1], b.min[2], b.max[0], b.max[1], b.max[2]}) j.value(hex(v));
      j.end_array();
    }
    j.end_object().end_object();
  }
  j.end_object();
}

std::string records_sha256(const std::map<std::string, FileRecord>& files,
                           const std::map<std::string, std::string>& edits) {
  JsonWriter j;
  j.begin_object();
  write_records(j, files, edits);
  j.end_object();
  return sha256_hex(j.str());
}

PreviousBuild read_previous_build(const fs::path& out) {
  PreviousBuild p;
  std::error_code ec;
  if (!fs::exists(out / "r3dm-edit.lock", ec)) {
    p.absent_because = "no previous build";
    return p;
  }
  auto text = read_file_bounded(out / "r3dm-edit.lock", uint64_t(1) << 30);
  auto json = text.ok() ? parse_json(*text) : Result<JsonValue>(text.status());
  if (!json.ok() || !json->is_object() || !json->members.count("files")) {
    p.absent_because =
        "the previous lock file cannot be used (" +
        (json.ok() ? std::string("written by an older r3dm-edit") : json.status().message()) + ")";
    return p;
  }
  for (const auto& [path, f] : (*json)["files"].members) p.files[path] = read_record(f);
  for (const auto& [id, t] : (*json)["edits"].members) p.edits[id] = t.str();
  // The records as read must be the records written: the bounds of a kept file feed its
  // rebuilt parent, and a value changed in the lock would reach the output unseen.
  if ((*json)["records_sha256"].str() != records_sha256(p.files, p.edits)) {
    p.files.clear(), p.edits.clear();
    p.absent_because =
        (*json)["records_sha256"].str().empty()
            ? "the previous lock file cannot be used (written by an older r3dm-edit)"
            : "the previous lock file was changed since its build (its records do not match "
              "their checksum)";
    return p;
  }
  p.present = true;
  return p;
}

}  // namespace r3dm::exec
