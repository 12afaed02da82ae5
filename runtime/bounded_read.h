#pragma once
// Reading a file r3dm-edit did not write: it must be a regular file after following symlinks (a
// FIFO would block, a device never ends, a directory is not a file) and no larger than a limit.
// The one reader of untrusted files; input_file.h adds the per-kind limits and messages of
// manifest inputs.
#include <cstdint>
#include <filesystem>
#include <string>

#include "runtime/result.h"

namespace r3dm {

// The whole file. Input errors (Status::input()): "no such file", "is a directory", "not a
// regular file", "larger than N bytes". I/O errors: anything the read itself reports.
Result<std::string> read_file_bounded(const std::filesystem::path& file, uint64_t max_bytes);

}  // namespace r3dm
