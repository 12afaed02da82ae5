// r3dm-edit merge: the shards of a sharded build joined into one dataset.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "cli/commands.h"
#include "cli/exit_codes.h"
#include "cli/output.h"
#include "cli/parse.h"
#include "runtime/merge.h"

namespace r3dm::cli {

int merge(int argc, char** argv) {
  CLI::App app{
      "Join the partial outputs of 'build --shard I/N' (one per I) into one dataset at --out: "
      "checks that they come "
      "from one plan and cover it exactly; the result is the same bytes as a single-process "
      "build."};
  app.name("r3dm-edit merge");
  std::vector<std::string> shards;
  std::string out;
  app.add_option("SHARD", shards, "the shards' output folders, all N of them")->required();
  app.add_option("--out", out,
                 "the merged dataset folder (replaced if it is a previous build output)")
      ->required();
  if (int rc = parse(app, argc, argv); rc >= 0) return rc;
  std::vector<std::filesystem::path> paths(shards.begin(), shards.end());
  auto r = merge_shards(paths, out);
  if (!r.ok()) {
    std::fprintf(stderr, "r3dm-edit merge: error: %s\n", r.status().message().c_str());
    return r.status().input() ? exit_code::kFailed : exit_code::kRuntime;
  }
  say("merge: %zu shard(s), %zu rewritten file(s) into %s\n", r->shards, r->files, out.c_str());
  return exit_code::kOk;
}

}  // namespace r3dm::cli
