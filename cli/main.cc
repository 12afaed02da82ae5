// r3dm-edit: the subcommand table, "did you mean", and nothing else.
#include <osg/Notify>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/exit_codes.h"
#include "compiler/suggest.h"
#include "runtime/version.h"

namespace {

struct Command {
  const char* name;
  const char* summary;
  int (*run)(int, char**);
};

const Command kCommands[] = {
    {"synth", "make an R3DM dataset from an elevation raster or the procedural demo terrain", r3dm::cli::synth},
    {"inspect", "describe a dataset; --check verifies its structure", r3dm::cli::inspect},
    {"validate", "check manifests: every problem at its source position", r3dm::cli::validate},
    {"fmt", "rewrite a manifest in the canonical form, or convert TOML <-> XML", r3dm::cli::fmt},
    {"schema", "print the manifest schemas (JSON Schema or XSD) generated from the key declarations", r3dm::cli::schema},
    {"plan", "resolve a manifest against a dataset: every edit's tiles, files and nodes at every level", r3dm::cli::plan},
    {"build", "bake a manifest's edits through every level of detail into a new dataset", r3dm::cli::build},
    {"explain", "why a build output's files were rebuilt or kept (incremental builds)", r3dm::cli::explain},
    {"select", "the finest tiles under an area, with the file and transform of every level", r3dm::cli::select},
    {"extract", "merge the finest tiles under an area into one file for a modelling tool", r3dm::cli::extract},
    {"snapshot", "a top-down hillshade PNG of one level of a dataset (for before/after reviews)", r3dm::cli::snapshot},
    {"demo", "run the main job on the procedural sample dataset", r3dm::cli::demo},
};

void usage(FILE* f) {
  std::fprintf(f, "usage: r3dm-edit COMMAND [options]   (r3dm-edit COMMAND --help for its options)\n\ncommands:\n");
  for (const Command& c : kCommands) std::fprintf(f, "  %-10s %s\n", c.name, c.summary);
}

}  // namespace

int main(int argc, char** argv) {
  // OSG plugins chat on stdout at NOTICE level (e.g. OBJ files without materials).
  if (!std::getenv("OSG_NOTIFY_LEVEL")) osg::setNotifyLevel(osg::WARN);
  if (argc < 2) {
    usage(stderr);
    return r3dm::exit_code::kUsage;
  }
  const std::string name = argv[1];
  if (name == "-h" || name == "--help" || name == "help") {
    usage(stdout);
    return r3dm::exit_code::kOk;
  }
  if (name == "--version" || name == "version") {
    std::printf("r3dm-edit %s\n", r3dm::version());
    return r3dm::exit_code::kOk;
  }
  std::vector<std::string> names;
  for (const Command& c : kCommands) {
    if (name == c.name) return c.run(argc - 1, argv + 1);
    names.push_back(c.name);
  }
  const std::string guess = r3dm::suggest(name, names);
  std::fprintf(stderr, "r3dm-edit: unknown command '%s'%s\n", name.c_str(),
               guess.empty() ? "" : (", did you mean '" + guess + "'?").c_str());
  usage(stderr);
  return r3dm::exit_code::kUsage;
}
