#pragma once
// Helpers shared by the integration tests: temporary folders, small datasets, file bytes.
#include <filesystem>
#include <map>
#include <string>

#include <optional>

#include "compiler/diagnostics.h"
#include "runtime/plan.h"
#include "runtime/synth/synth.h"

namespace r3dm::test {

// A fresh empty folder under the build's temp area, removed at exit of the test binary.
std::filesystem::path temp_dir(const std::string& name);

// Every regular file below `dir` by relative path, with its bytes.
std::map<std::string, std::string> read_tree(const std::filesystem::path& dir);

// Options for a small procedural dataset (256 m x 256 m, 3 levels, 32 texels): fast to make.
SynthOptions small_options(const std::filesystem::path& out);

// Writes `text` to `file`, validates it and resolves it against `dataset`: the plan, or nullopt
// with the reasons in `diags`.
std::optional<Plan> plan_manifest(const std::filesystem::path& file, const std::string& text,
                                  const std::filesystem::path& dataset, Diagnostics& diags);

// Path of ../shared/data/<rel>; "" when the shared data is not present.
std::string shared_data(const std::string& rel);

// Runs a shell command, returns its exit status and captures stdout+stderr into `output`.
int run(const std::string& command, std::string* output = nullptr);

}  // namespace r3dm::test
