#pragma once
// Shell completion generated from the subcommand table and each subcommand's own options.
#include <span>
#include <string>

namespace r3dm::cli {

struct Command {
  const char* name;
  const char* summary;
  int (*run)(int, char**);
};

// A bash completion script for r3dm-edit: command names, then each command's options (asked
// from the command itself through collect_options), files elsewhere.
std::string bash_completion(std::span<const Command> commands);

}  // namespace r3dm::cli
