#pragma once
// Input files read on behalf of a manifest (manifests, GeoJSON, models, OBJ material files):
// regular files only, bounded in size, and -- unless allowed -- inside one folder by real path.
// FIFOs and devices are refused before they are opened, so nothing blocks or reads forever.
#include <cstdint>
#include <filesystem>
#include <string>

#include "runtime/result.h"

namespace r3dm {

// What a file is for: picks its size limit. Limits are documented in docs/manifest.md and can
// be overridden (in MiB) by the environment variable named by input_limit_variable().
enum class InputKind { kManifest, kGeoJson, kModel };

// The size limit of a kind in bytes: R3DM_MAX_<KIND>_MIB if set to a positive integer, else
// the default (manifest 64 MiB, GeoJSON 256 MiB, model 2 GiB; OBJ material files count as
// models).
uint64_t input_limit(InputKind kind);
const char* input_limit_variable(InputKind kind);

// Checks that `path` (after following symlinks) is an existing regular file no larger than the
// kind's limit. Errors read "<path>: is a directory", "<path>: is not a regular file (a FIFO)",
// "<path>: does not exist", "<path>: is N bytes, over the 64 MiB limit for manifests (set
// R3DM_MAX_MANIFEST_MIB to raise it)". Never opens the file.
Status check_input_file(const std::string& path, InputKind kind);

// check_input_file, then reads the whole file. A failed allocation is an error naming the file.
Result<std::string> read_input_file(const std::string& path, InputKind kind);

// The real path of `path` (symlinks followed, made absolute); for a file that does not exist,
// the real path of its closest existing folder joined with the rest.
std::filesystem::path real_path(const std::filesystem::path& path);

// True when real path `p` is `root` or lies below it (both real paths).
bool is_inside(const std::filesystem::path& p, const std::filesystem::path& root);

}  // namespace r3dm
