#pragma once
// Shared option parsing of the subcommands.
#include <CLI/CLI.hpp>

namespace r3dm::cli {

// Parses; returns -1 to go on, or the exit status (0 after --help, kUsage on errors).
int parse(CLI::App& app, int argc, char** argv);

}  // namespace r3dm::cli
