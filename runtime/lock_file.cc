#include "runtime/lock_file.h"

#include "runtime/bounded_read.h"
#include "runtime/json.h"
#include "runtime/json_read.h"
#include "runtime/sha256.h"
#include "runtime/version.h"

namespace r3dm {

namespace fs = std::filesystem;

LockContents lock_contents(const Plan& plan, const std::vector<std::string>& texts,
                           const fs::path& src, const fs::path& staging, const LockHashes& hashes,
                           const std::map<std::string, exec::FileRecord>& records) {
  LockContents c;
  c.tool = std::string("r3dm-edit ") + version();
  c.manifest = fs::path(plan.manifest).filename().string();
  c.manifest_sha256 = plan.manifest_hash;
  c.plan_sha256 = plan.hash;
  c.dataset_in = sha256_file(src / "dataset.xml");
  c.dataset_out = sha256_file(staging / "dataset.xml");
  c.files = hashes;
  // Model and patch files by their path relative to the manifest's real folder: the lock is the
  // same on every machine and in every folder that builds the same checkout.
  std::error_code ec;
  const fs::path base = fs::weakly_canonical(fs::absolute(plan.manifest).parent_path(), ec);
  for (const PlanEdit& e : plan.edits) {
    const std::string file = std::visit([](const auto& op) { return ops::input_file(op); }, e.op);
    if (!file.empty())
      c.models[fs::weakly_canonical(file, ec).lexically_relative(base).generic_string()] =
          sha256_file(file);
  }
  for (size_t i = 0; i < plan.edits.size(); ++i) c.edits[plan.edits[i].id] = texts[i];
  c.records = records;
  return c;
}

std::string lock_json(const LockContents& c) {
  JsonWriter j;
  j.begin_object();
  j.key("tool").value(c.tool);
  j.key("manifest").value(c.manifest);
  j.key("manifest_sha256").value(c.manifest_sha256);
  j.key("plan_sha256").value(c.plan_sha256);
  j.key("inputs").begin_object();
  j.key("dataset.xml").value(c.dataset_in);
  for (const auto& [path, h] : c.files) j.key(path).value(h.in);
  for (const auto& [path, h] : c.models) j.key(path).value(h);
  j.end_object();
  j.key("outputs").begin_object();
  j.key("dataset.xml").value(c.dataset_out);
  for (const auto& [path, h] : c.files) j.key(path).value(h.out);
  j.end_object();
  exec::write_records(j, c.records, c.edits);
  // (A checksum of the records, which an incremental build trusts for the bounds of the files
  // it keeps: a lock file edited or damaged since is not used.)
  j.key("records_sha256").value(exec::records_sha256(c.records, c.edits));
  if (c.shard) {
    j.key("shard")
        .begin_object()
        .key("index")
        .value(c.shard->index)
        .key("count")
        .value(c.shard->count)
        .key("plan_files")
        .begin_array();
    for (const std::string& f : c.shard->plan_files) j.value(f);
    j.end_array().end_object();
  }
  j.end_object();
  return j.str();
}

Result<LockContents> read_lock(const fs::path& file) {
  auto text = read_file_bounded(file, uint64_t(1) << 30);
  if (!text.ok()) return text.status();
  auto v = parse_json(*text);
  if (!v.ok()) return Status::input_error(file.string() + ": " + v.status().message());
  const JsonValue& j = *v;
  LockContents c;
  c.tool = j["tool"].str(), c.manifest = j["manifest"].str(),
  c.manifest_sha256 = j["manifest_sha256"].str();
  c.plan_sha256 = j["plan_sha256"].str();
  c.dataset_in = j["inputs"]["dataset.xml"].str(),
  c.dataset_out = j["outputs"]["dataset.xml"].str();
  for (const auto& [path, h] : j["outputs"].members)
    if (path != "dataset.xml") c.files[path] = {j["inputs"][path].str(), h.str()};
  for (const auto& [path, h] : j["inputs"].members)
    if (path != "dataset.xml" && !c.files.count(path)) c.models[path] = h.str();
  for (const auto& [id, t] : j["edits"].members) c.edits[id] = t.str();
  for (const auto& [path, f] : j["files"].members) c.records[path] = exec::read_record(f);
  if (j["shard"].is_object()) {
    LockShard s;
    s.index = std::atoi(j["shard"]["index"].str().c_str());
    s.count = std::atoi(j["shard"]["count"].str().c_str());
    for (const JsonValue& f : j["shard"]["plan_files"].items) s.plan_files.push_back(f.str());
    c.shard = s;
  }
  if (c.plan_sha256.empty())
    return Status::input_error(file.string() + ": not an r3dm-edit lock file");
  return c;
}

}  // namespace r3dm
