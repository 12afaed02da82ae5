// r3dm-edit: the subcommand table, global flags, version, "did you mean", and nothing else.
#include <gdal.h>
#include <proj.h>

#include <cstdio>
#include <cstring>
#include <osg/Version>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/completion.h"
#include "cli/exit_codes.h"
#include "cli/output.h"
#include "cli/parse.h"
#include "compiler/suggest.h"
#include "runtime/version.h"

namespace {

int completion(int argc, char** argv);

const r3dm::cli::Command kCommands[] = {
    {"synth", "make an R3DM dataset from an elevation raster or the procedural demo terrain",
     r3dm::cli::synth},
    {"inspect", "describe a dataset; --check verifies its structure", r3dm::cli::inspect},
    {"validate", "check manifests: every problem at its source position", r3dm::cli::validate},
    {"fmt", "rewrite a manifest in the canonical form, or convert TOML <-> XML", r3dm::cli::fmt},
    {"schema",
     "print the manifest schemas (JSON Schema or XSD) generated from the key declarations",
     r3dm::cli::schema},
    {"plan",
     "resolve a manifest against a dataset: every edit's tiles, files and nodes at every level",
     r3dm::cli::plan},
    {"build", "bake a manifest's edits through every level of detail into a new dataset",
     r3dm::cli::build},
    {"diff",
     "what changed between two manifests (files or git REV:path): per edit, keys, footprints, "
     "files",
     r3dm::cli::diff},
    {"compare",
     "what differs between two datasets, per level: files, tiles, vertices, triangles, largest "
     "|dz|",
     r3dm::cli::compare},
    {"explain", "why a build output's files were rebuilt or kept (incremental builds)",
     r3dm::cli::explain},
    {"merge", "join the partial outputs of 'build --shard I/N' into one dataset", r3dm::cli::merge},
    {"select", "the finest tiles under an area, with the file and transform of every level",
     r3dm::cli::select},
    {"extract", "merge the finest tiles under an area into one file for a modelling tool",
     r3dm::cli::extract},
    {"snapshot", "a top-down hillshade PNG of one level of a dataset (for before/after reviews)",
     r3dm::cli::snapshot},
    {"view", "open a dataset's root.osgb in osgviewer", r3dm::cli::view},
    {"demo", "run the main job on the procedural sample dataset", r3dm::cli::demo},
    {"completion", "print the bash completion script (generated from this table)", completion},
};

int completion(int argc, char** argv) {
  CLI::App app{
      "Print the bash completion script of r3dm-edit, generated from its subcommand table."};
  app.name("r3dm-edit completion");
  std::string shell = "bash";
  app.add_option("SHELL", shell, "shell to complete for")->check(CLI::IsMember({"bash"}));
  if (int rc = r3dm::cli::parse(app, argc, argv); rc >= 0) return rc;
  std::fputs(r3dm::cli::bash_completion(kCommands).c_str(), stdout);
  return r3dm::exit_code::kOk;
}

void usage(FILE* f) {
  std::fprintf(
      f,
      "Usage: r3dm-edit [-q|-v] COMMAND [options]   (r3dm-edit COMMAND --help for its options)\n\n"
      "commands:\n");
  for (const auto& c : kCommands) std::fprintf(f, "  %-11s %s\n", c.name, c.summary);
  std::fprintf(
      f,
      "\noptions (also accepted after COMMAND):\n"
      "  -h, --help     this help\n"
      "  -V, --version  print the version of r3dm-edit and of OpenSceneGraph, PROJ and GDAL\n"
      "  -q, --quiet    print nothing but errors\n"
      "  -v, --verbose  more detail, including OpenSceneGraph's own notices\n"
      "  --progress     draw the progress bar even when stderr is not a terminal\n"
      "\nexit status: 0 ok, 1 the input has errors or a check failed, 2 bad command line,\n"
      "3 I/O or environment failure (e.g. a missing dataset)\n");
}

void print_version() {
  std::printf("r3dm-edit %s\nOpenSceneGraph %s\nPROJ %s\nGDAL %s\n", r3dm::version(),
              osgGetVersion(), proj_info().version, GDALVersionInfo("RELEASE_NAME"));
}

}  // namespace

int main(int argc, char** argv) {
  r3dm::cli::route_osg_notices();
  // Global flags before the command.
  int first = 1;
  for (; first < argc; ++first) {
    const std::string a = argv[first];
    if (a == "-q" || a == "--quiet")
      r3dm::cli::output().verbosity = 0;
    else if (a == "-v" || a == "--verbose")
      r3dm::cli::output().verbosity = 2;
    else if (a == "--progress")
      r3dm::cli::output().force_progress = true;
    else
      break;
  }
  if (first >= argc) {
    usage(stderr);
    return r3dm::exit_code::kUsage;
  }
  const std::string name = argv[first];
  if (name == "-h" || name == "--help" || name == "help") {
    usage(stdout);
    return r3dm::exit_code::kOk;
  }
  if (name == "-V" || name == "--version" || name == "version") {
    print_version();
    return r3dm::exit_code::kOk;
  }
  std::vector<std::string> names;
  for (const auto& c : kCommands) {
    if (name == c.name) return c.run(argc - first, argv + first);
    names.push_back(c.name);
  }
  for (const char* g : {"--help", "--version", "--quiet", "--verbose", "--progress"})
    names.push_back(g);
  const std::string guess = r3dm::suggest(name, names);
  std::fprintf(stderr, "r3dm-edit: unknown %s '%s'%s\n", name[0] == '-' ? "option" : "command",
               name.c_str(), guess.empty() ? "" : (", did you mean '" + guess + "'?").c_str());
  usage(stderr);
  return r3dm::exit_code::kUsage;
}
