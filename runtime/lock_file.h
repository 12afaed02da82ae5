#pragma once
// OUT/r3dm-edit.lock: what a build read and wrote, by content (SHA-256), so that a rebuild can
// be checked byte for byte. Nothing in it depends on where the project or the dataset lies, on
// the working folder or on how paths were spelled: models are named relative to the manifest.
#include <filesystem>
#include <map>
#include <string>

#include "runtime/exec/build_record.h"
#include "runtime/plan.h"

namespace r3dm {

struct FileHashes {
  std::string in, out;  // SHA-256 of the source file and of the file written
};
using LockHashes = std::map<std::string, FileHashes>;  // by path relative to the dataset

// The lock file's JSON. `src` is the source dataset (for dataset.xml's hash), `staging` the
// folder that holds the new dataset.xml.
// `records`: what each rewritten file was made from, for the next (incremental) build.
std::string lock_file_json(const Plan& plan, const std::filesystem::path& src, const std::filesystem::path& staging,
                           const LockHashes& hashes, const std::map<std::string, exec::FileRecord>& records);

}  // namespace r3dm
