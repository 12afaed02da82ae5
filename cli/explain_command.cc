// r3dm-edit explain: why each file of a build output was rebuilt or kept.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "cli/commands.h"
#include "cli/exit_codes.h"
#include "cli/parse.h"
#include "runtime/explain_report.h"

namespace r3dm::cli {

int explain(int argc, char** argv) {
  CLI::App app{
      "Why the build at OUT rebuilt or kept each file (as ninja -d explain): which edits touch it "
      "and what changed "
      "since the previous build: an edit added, removed or modified (with the key), a model file, "
      "the source tile, "
      "the tool version."};
  app.name("r3dm-edit explain");
  std::string out;
  std::vector<std::string> select;
  bool json = false;
  app.add_option("OUT", out, "a build output folder")->required();
  app.add_option("FILE_OR_TILE", select,
                 "files (relative to OUT) or tiles (map_L_X_Y) to explain; default all");
  app.add_flag("--json", json, "machine-readable (docs/building.md)");
  if (int rc = parse(app, argc, argv); rc >= 0) return rc;
  auto r = explain_report(out, select, json);
  if (!r.ok()) {
    std::fprintf(stderr, "r3dm-edit explain: %s\n", r.status().message().c_str());
    return r.status().input() ? exit_code::kFailed : exit_code::kRuntime;
  }
  std::fputs(r->c_str(), stdout);
  return exit_code::kOk;
}

}  // namespace r3dm::cli
