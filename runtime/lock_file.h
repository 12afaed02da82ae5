#pragma once
// OUT/r3dm-edit.lock: what a build read and wrote, by content (SHA-256), so that a rebuild can
// be checked byte for byte, and what each rewritten file was made from (for incremental builds).
// Nothing in it depends on where the project or the dataset lies, on the working folder or on
// how paths were spelled: models are named relative to the manifest. A shard's lock also names
// its share and every file of the plan, so that merge can check the shards cover it exactly.
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "runtime/exec/build_record.h"
#include "runtime/plan.h"

namespace r3dm {

struct FileHashes {
  std::string in, out;  // SHA-256 of the source file and of the file written
};
using LockHashes = std::map<std::string, FileHashes>;  // by path relative to the dataset

struct LockShard {
  int index = 0, count = 0;             // 0-based
  std::vector<std::string> plan_files;  // every output file of the plan, all shards together
};

struct LockContents {
  std::string tool, manifest, manifest_sha256, plan_sha256;
  std::string dataset_in, dataset_out;  // SHA-256 of the source's and the output's dataset.xml
  LockHashes files;                     // tile files and descriptors
  std::map<std::string, std::string> models;  // model and patch files, relative to the manifest
  std::map<std::string, std::string> edits;   // edit id -> content text
  std::map<std::string, exec::FileRecord> records;
  std::optional<LockShard> shard;
};

// What a build records. `src`: the source dataset; `staging`: the folder with the new dataset.xml.
// `texts`: plan_edit_texts(plan).
LockContents lock_contents(const Plan& plan, const std::vector<std::string>& texts,
                           const std::filesystem::path& src, const std::filesystem::path& staging,
                           const LockHashes& hashes,
                           const std::map<std::string, exec::FileRecord>& records);
// The lock file's text (one fixed layout: the same contents give the same bytes).
std::string lock_json(const LockContents& c);
// A lock file read back (for merge). Input errors name the file.
Result<LockContents> read_lock(const std::filesystem::path& file);

}  // namespace r3dm
