#pragma once
// `r3dm-edit merge SHARD... --out OUT`: the partial outputs of `build --shard I/N` joined into
// one dataset, the same bytes as a single-process build (docs/workflows/scale.md).
#include <filesystem>
#include <vector>

#include "runtime/result.h"

namespace r3dm {

struct MergeSummary {
  size_t shards = 0, files = 0;
};

// Checks that the shards come from one plan (same plan hash, same shard count, every index once)
// and cover its files exactly (no file missing, none built twice); then stages OUT from them
// (hard links), writes dataset.xml (the extent over all shards), root.osgb, the lock file and
// the explanation as a single build would, and publishes OUT atomically (output_dir.h).
Result<MergeSummary> merge_shards(const std::vector<std::filesystem::path>& shards,
                                  const std::filesystem::path& out);

}  // namespace r3dm
