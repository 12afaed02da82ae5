// compare: what differs between two datasets (e.g. two builds), level by level.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "cli/commands.h"
#include "cli/exit_codes.h"
#include "cli/parse.h"
#include "runtime/compare.h"

namespace r3dm::cli {

int compare(int argc, char** argv) {
  CLI::App app{
      "Compare two datasets (e.g. two builds): per level the files and tiles that differ, their "
      "vertex "
      "and triangle counts on each side, and the largest |dz| of each differing tile."};
  app.name("r3dm-edit compare");
  std::string a, b;
  bool json = false, exit_code_flag = false;
  app.add_option("A", a, "the first dataset")->required();
  app.add_option("B", b, "the second dataset")->required();
  app.add_flag("--json", json, "machine-readable output");
  app.add_flag("--exit-code", exit_code_flag, "exit 1 when the datasets differ");
  if (int rc = parse(app, argc, argv); rc >= 0) return rc;
  for (const std::string& d : {a, b})
    if (int rc = check_dataset("compare", d); rc >= 0) return rc;
  auto c = compare_datasets(a, b);
  if (!c.ok()) {
    std::fprintf(stderr, "r3dm-edit compare: error: %s\n", c.status().message().c_str());
    return c.status().input() ? exit_code::kFailed : exit_code::kRuntime;
  }
  std::fputs((json ? comparison_json(*c) : comparison_text(*c)).c_str(), stdout);
  return exit_code_flag && !c->same() ? exit_code::kFailed : exit_code::kOk;
}

}  // namespace r3dm::cli
