#pragma once
// Shared option parsing of the subcommands.
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace r3dm::cli {

// Adds the common flags (-q, -v, --progress) and parses; returns -1 to go on, or the exit
// status: 0 after --help, kUsage on errors (an unknown option gets its closest known name).
int parse(CLI::App& app, int argc, char** argv);

// Completion support: while set, parse() records the app's option names here and returns 0
// without parsing, so every subcommand can be asked for its options from its own declaration.
void collect_options(std::vector<std::string>* sink);

}  // namespace r3dm::cli
