#pragma once
// What each output file of a build is made from, by content: the basis of incremental builds
// (a file whose inputs hash the same as in the previous build is kept) and of `explain`.
//
// A file's inputs are a Merkle tree: the tool version, the source dataset.xml, the file's source
// bytes and descriptor, the ordered operations on each of its transforms (PlanTile::hash: the
// edits' content, model and patch files by their bytes), for each propagated (non-direct) or
// patch edit on it the inputs of every finest tile that edit reads, and the inputs of each child
// file (whose boxes and heights its descriptor and bounding sphere take). Equal inputs give equal
// bytes: the executor is a deterministic function of exactly these.
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "runtime/plan.h"

namespace r3dm::exec {

struct FileInputs {
  std::string hash;  // SHA-256 over everything below
  std::string tool, dataset, source, descriptor;
  std::vector<std::pair<std::string, std::string>>
      ops;  // (edit id, edit content hash), first use order
  std::vector<std::pair<std::string, std::string>>
      propagation;  // (edit id, hash of its finest tiles' inputs)
  std::vector<std::pair<std::string, std::string>>
      children;  // (child file, its inputs hash or "source:" sha)
};

class HashCache;

// Inputs of every file of the plan, by path. `texts`: plan_edit_texts(plan). `src`: the source
// dataset's real path. Source files are hashed through `cache` where given (hash_cache.h).
std::map<std::string, FileInputs> file_inputs(const Plan& plan,
                                              const std::vector<std::string>& texts,
                                              const std::filesystem::path& src,
                                              HashCache* cache = nullptr);

}  // namespace r3dm::exec
