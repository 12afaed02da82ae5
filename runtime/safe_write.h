#pragma once
// Every byte r3dm-edit writes into a dataset goes through here. A file is written new beside its
// target (a unique temporary name), flushed, fsynced and renamed over the target. So a write never
// lands in an existing file: an output's untouched files are hard links into the user's source,
// and writing into one would change the source. A reader sees the old file or the whole new one.
//
// Fault injection for tests: R3DM_FAULT="N" makes the N-th step (each write, fsync and rename of
// the process, counted from 1) fail as if the disk were full; "N:kill" ends the process there as
// a kill would. Steps are counted in one order whatever the thread count only where the caller
// runs them in one order (the executor publishes sequentially).
#include <filesystem>
#include <string>
#include <string_view>

#include "runtime/result.h"

namespace r3dm {

// Writes `bytes` to `file` through a new temporary file and a rename; fsyncs the file.
// Errors name the file: "no space left on device writing <file>", "I/O error writing <file>".
Status write_file_atomic(const std::filesystem::path& file, std::string_view bytes);

// rename(2) with the fault hook and an error naming both paths.
Status rename_path(const std::filesystem::path& from, const std::filesystem::path& to);

// Swaps two existing paths in one step (renameat2 RENAME_EXCHANGE), with the fault hook: what
// makes a publish leave no moment without OUT. `*swapped` false (and ok) where the file system
// cannot (the caller then renames twice).
Status exchange_paths(const std::filesystem::path& a, const std::filesystem::path& b,
                      bool* swapped);

// fsync(2) of a folder, so that renames into it survive a power cut.
Status fsync_dir(const std::filesystem::path& dir);

// The fault hook itself: counts a step; fails (or kills the process) at the configured step.
// `what` is "write", "fsync" or "rename". Used by every step above and by the publisher.
Status fault_point(const char* what, const std::filesystem::path& file);

// The message for an errno while writing `file` ("no space left on device writing ...").
std::string write_error(int err, const std::filesystem::path& file);

}  // namespace r3dm
