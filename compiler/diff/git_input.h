#pragma once
// Manifests at a git revision ("REV:path", as `git show` takes them) for `r3dm-edit diff`.
// The manifest's folder at that revision is copied, blob by blob, into a private temporary
// folder, so its relative inputs (GeoJSON, models, patch extracts) are read at the same revision
// and the usual containment rules apply: an input outside that folder is not there.
#include <filesystem>
#include <string>
#include <vector>

#include "runtime/result.h"

namespace r3dm {

// True when `spec` is not an existing file and has the form REV:path.
bool is_git_spec(const std::string& spec);

// A fresh folder (mode 0700) under $TMPDIR, removed with everything in it on destruction.
class TempFolder {
 public:
  TempFolder();
  ~TempFolder();
  TempFolder(const TempFolder&) = delete;
  TempFolder& operator=(const TempFolder&) = delete;
  const std::filesystem::path& path() const { return path_; }
  bool ok() const { return !path_.empty(); }

 private:
  std::filesystem::path path_;
};

// Limits of one materialized folder (hostile or huge repositories get a clear error).
constexpr size_t kGitMaxFiles = 20000;
constexpr uint64_t kGitMaxBytes = 512ull << 20;

// Copies the folder of the manifest named by `spec` (REV:path; a path starting with ./ or ../
// is relative to the working folder, as for git show, else to the repository's top) at REV into
// `into`, and returns the copy's path of the manifest. Symbolic links and submodules are not
// copied. An input error names the spec (no such revision, no such file, over the limits); a
// runtime error when git itself cannot run.
Result<std::string> materialize_git_manifest(const std::string& spec,
                                             const std::filesystem::path& into);

// Runs git with `args` (no shell) in `dir`; its stdout, at most `limit` bytes, or an error
// with its stderr's first line.
Result<std::string> run_git(const std::filesystem::path& dir, const std::vector<std::string>& args,
                            size_t limit = 64u << 20);

}  // namespace r3dm
