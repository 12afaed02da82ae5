#include "runtime/lock_file.h"

#include "runtime/json.h"
#include "runtime/sha256.h"
#include "runtime/version.h"

namespace r3dm {

namespace fs = std::filesystem;

std::string lock_file_json(const Plan& plan, const fs::path& src, const fs::path& staging, const LockHashes& hashes,
                           const std::map<std::string, exec::FileRecord>& records) {
  JsonWriter j;
  j.begin_object();
  j.key("tool").value(std::string("r3dm-edit ") + version());
  j.key("manifest").value(fs::path(plan.manifest).filename().string());
  j.key("manifest_sha256").value(plan.manifest_hash);
  j.key("plan_sha256").value(plan.hash);
  j.key("inputs").begin_object();
  j.key("dataset.xml").value(sha256_file(src / "dataset.xml"));
  for (const auto& [path, h] : hashes) j.key(path).value(h.in);
  // Model and patch files by their path relative to the manifest's real folder: the lock is the
  // same on every machine and in every folder that builds the same checkout.
  std::error_code ec;
  const fs::path base = fs::weakly_canonical(fs::absolute(plan.manifest).parent_path(), ec);
  std::map<std::string, std::string> models;
  for (const PlanEdit& e : plan.edits)
    if (!e.model_file.empty())
      models[fs::weakly_canonical(e.model_file, ec).lexically_relative(base).generic_string()] = sha256_file(e.model_file);
  for (const auto& [path, h] : models) j.key(path).value(h);
  j.end_object();
  j.key("outputs").begin_object();
  j.key("dataset.xml").value(sha256_file(staging / "dataset.xml"));
  for (const auto& [path, h] : hashes) j.key(path).value(h.out);
  j.end_object();
  std::map<std::string, std::string> edits;
  for (const PlanEdit& e : plan.edits) edits[e.id] = plan_edit_text(e);
  exec::write_records(j, records, edits);
  j.end_object();
  return j.str();
}

}  // namespace r3dm
