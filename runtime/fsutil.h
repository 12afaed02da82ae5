#pragma once
// Small filesystem helpers (staging and publishing: output_dir.h; writing: safe_write.h).
#include <cstdint>
#include <filesystem>
#include <string>

#include "runtime/result.h"

namespace r3dm {

// True if `inner` is `outer` or lies inside it (after resolving both).
bool path_within(const std::filesystem::path& inner, const std::filesystem::path& outer);
// The same for two paths already resolved (fs::canonical): compared by their components only,
// without the file system (a build checks hundreds of paths against its source and OUT).
bool real_path_within(const std::filesystem::path& inner, const std::filesystem::path& outer);

// The nearest folder holding `file` (after symbolic links) that is an R3DM dataset (has a
// dataset.xml), or "": where a command must not write a file of its own (a dataset's files may be
// hard links into another dataset).
std::filesystem::path dataset_around(const std::filesystem::path& file);

// A file's extension in lower case, with its dot (".obj" for "Tower.OBJ"): what picks a format.
std::string lowercase_extension(const std::filesystem::path& file);

// Sum of the sizes of the regular files below `dir`.
uint64_t tree_size(const std::filesystem::path& dir);

}  // namespace r3dm
