#pragma once
// Filesystem steps shared by every command that writes a dataset: staging and publishing.
#include <cstdint>
#include <filesystem>
#include <string>

#include "runtime/result.h"

namespace r3dm {

// The staging folder for `out`: a hidden sibling, so that the final rename stays on one
// filesystem and a killed run never leaves a half-written `out`.
std::filesystem::path staging_path(const std::filesystem::path& out);

// Removes a stale staging folder and creates it empty.
Status prepare_staging(const std::filesystem::path& staging);

// Moves `staging` to `out`. An existing `out` is replaced only when `replace` is true (it is
// moved aside first and removed after the new one is in place).
Status publish(const std::filesystem::path& staging, const std::filesystem::path& out, bool replace);

// True if `inner` is `outer` or lies inside it (after resolving both).
bool path_within(const std::filesystem::path& inner, const std::filesystem::path& outer);

// A file's extension in lower case, with its dot (".obj" for "Tower.OBJ"): what picks a format.
std::string lowercase_extension(const std::filesystem::path& file);

// Sum of the sizes of the regular files below `dir`.
uint64_t tree_size(const std::filesystem::path& dir);

}  // namespace r3dm
