#pragma once
// Helpers shared by the integration tests: temporary folders, small datasets, file bytes.
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>

#include "compiler/diagnostics.h"
#include "runtime/kernels/tin_locator.h"
#include "runtime/plan.h"
#include "runtime/synth/synth.h"
#include "runtime/tile_io.h"

namespace r3dm::test {

// A fresh empty folder under the build's temp area, removed at exit of the test binary.
std::filesystem::path temp_dir(const std::string& name);

// A whole file's bytes ("" when it cannot be read).
std::string slurp(const std::filesystem::path& file);
// Writes `text` as the whole file, creating its folder.
void spit(const std::filesystem::path& file, const std::string& text);

// Golden files (what a user reads: diagnostics, plans, diffs, output digests): `got` must equal
// the file `golden`. With R3DM_UPDATE_GOLDEN=1 the file is written instead, for the change to be
// reviewed as its diff. `what` names the case in the failure message.
void expect_golden(const std::filesystem::path& golden, const std::string& got,
                   const std::string& what);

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

// Manifests for the small dataset (small_options): a flatten with a blend ("pad", in the file
// 14/4194/map_14_4194_50586) and an offset ("dyke", in 14/4195/map_14_4195_50587). kPadManifest
// is a whole manifest; kDykeEdit is one more [[edit]] to append to it.
extern const char* const kPadManifest;
extern const char* const kDykeEdit;

// SHA-256 over every file below `dir` (path and content) but those named in `except`;
// "(absent)" when `dir` does not exist.
std::string sha_tree(const std::filesystem::path& dir, const std::set<std::string>& except = {});

// Every transform of `level` in the dataset at `ds` (every .osgb file below it), with its mesh.
std::map<TileKey, TileMesh> level_meshes(const std::filesystem::path& ds, int level);

// One level's surface in world coordinates: height at (x, y) from the first tile holding it.
struct LevelSurface {
  std::vector<WorldMesh> meshes;
  std::vector<std::unique_ptr<MeshSurface>> tiles;
  std::optional<double> at(double x, double y) const;
};
LevelSurface level_surface(const std::filesystem::path& ds, int level);

// Runs a shell command, returns its exit status and captures stdout+stderr into `output`.
int run(const std::string& command, std::string* output = nullptr);

// The CLI run in `dir` with `args`, at most 30 s (a hang shows as exit 124).
int cli_in(const std::filesystem::path& dir, const std::string& args, std::string* output);

// A fresh copy of the folder `from` at `to` (whatever was there removed first); returns `to`.
std::filesystem::path fresh_copy(const std::filesystem::path& from,
                                 const std::filesystem::path& to);

}  // namespace r3dm::test
