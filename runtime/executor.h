#pragma once
// The build executor: runs a plan (its only input) against the plan's dataset and publishes
// a complete edited dataset. The only code that writes edited datasets.
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "runtime/plan.h"
#include "runtime/progress.h"
#include "runtime/result.h"

namespace r3dm {

struct BuildOptions {
  std::filesystem::path out;
  int jobs = 1;
  ProgressFn progress;
  // Test hook: called after each rewritten file with the count so far (may abort the process).
  std::function<void(size_t)> after_file;
  bool wait = true;    // another build holds OUT: wait (true) or fail at once
  bool clean = false;  // rebuild every file, even where the previous build at OUT could be kept
  // Sharded: build only share `shard_index` (0-based) of `shard_count` (0: everything), into a
  // partial OUT that `merge_shards` (runtime/merge.h) joins with the others.
  int shard_index = 0, shard_count = 0;
  std::function<void(const std::string&)> note;  // told once when waiting for that build
};

struct BuildSummary {
  std::map<int, size_t> tiles_per_level;  // rewritten transforms
  size_t files_rewritten = 0, files_kept = 0, files_linked = 0, files_copied = 0;
  size_t vertices_moved = 0, triangles_added = 0;
  double seconds = 0;
  std::vector<std::string> recovered;  // what was found of an interrupted earlier build, and done
};

// Contract:
//  - the source dataset is only read; `out` must not be inside it nor contain it; every file read
//    or linked resolves (after symbolic links) inside it, else an input error naming the file;
//  - one build per `out` at a time (OutputDir: a flock beside it); the result is written into a
//    fresh staging folder and published by rename, so a build killed at any moment leaves the
//    previous `out` or the complete new one (after the next build's recovery);
//  - every file is written new and renamed into place (safe_write.h), never written into, so a
//    hard link can never carry a write back into the source;
//  - files the plan does not touch are hard-linked (copied where links are impossible);
//  - a corrupt source tile or descriptor the plan reads is an input error (Status::input()),
//    and nothing is published;
//  - same plan and dataset -> byte-identical output for any `jobs`;
//  - `out/r3dm-edit.lock` lists the SHA-256 of every input read and every output written, and
//    what each rewritten file was made from: a later build keeps every file whose inputs are
//    unchanged (incremental; `clean` turns it off). The result is the same bytes either way,
//    but for `out/r3dm-edit.explain.json`, which says why each file was rebuilt or kept.
Result<BuildSummary> build(const Plan& plan, const BuildOptions& options);

}  // namespace r3dm
