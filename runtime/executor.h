#pragma once
// The build executor: runs a plan (its only input) against the plan's dataset and publishes
// a complete edited dataset. The only code that writes edited datasets.
#include <filesystem>
#include <functional>
#include <map>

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
  std::string manifest_text_hash;  // for the lock file
};

struct BuildSummary {
  std::map<int, size_t> tiles_per_level;  // rewritten transforms
  size_t files_rewritten = 0, files_linked = 0, files_copied = 0;
  size_t vertices_moved = 0, triangles_added = 0;
  double seconds = 0;
};

// Contract:
//  - the source dataset is only read; `out` must not be inside it nor contain it;
//  - the result is written into a staging folder beside `out` and published by rename, so a
//    build killed at any moment leaves the previous `out` as it was;
//  - files the plan does not touch are hard-linked (copied where links are impossible);
//  - same plan and dataset -> byte-identical output for any `jobs`;
//  - `out/r3dm-edit.lock` lists the SHA-256 of every input read and every output written.
Result<BuildSummary> build(const Plan& plan, const BuildOptions& options);

}  // namespace r3dm
