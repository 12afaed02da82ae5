#pragma once
// An output dataset folder OUT being (re)built: one writer at a time, a staging folder that is
// provably ours, an atomic publish, and recovery from a crash at any step.
//
//   <parent>/.<name>.r3dm-lock          flock(2)ed for the whole build; holds the owner's pid
//   <parent>/.<name>.r3dm-staging-<id>/ the new dataset; <id> = pid and random, with a marker
//                                        file (.r3dm-staging) until it is published
//   <parent>/.<name>.r3dm-journal        written before the publish renames: which staging
//                                        folder replaces OUT and where the previous OUT goes
//   <parent>/.<name>.r3dm-old-<id>/      the previous OUT, between the two renames
//
// Nothing is ever deleted unless it carries our marker or is named by our journal, and never a
// folder that holds one of the protected paths (the source dataset).
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "runtime/result.h"

namespace r3dm {

// OUT as the operating system resolves it: its parent's real path (symbolic links and ".."
// resolved in order, as open(2) would) and its own name, not followed. Input error for an empty
// name, "." or "..".
Result<std::filesystem::path> resolve_output_path(const std::filesystem::path& out);

struct OutputDirOptions {
  bool wait = true;                            // false: fail at once if another build holds OUT
  std::vector<std::filesystem::path> protect;  // never deleted, never inside what is deleted
  // Told once when waiting for another build's lock (e.g. printed by the CLI).
  std::function<void(const std::string&)> note;
};

// A shared lock on a dataset a build reads (its source): the same lock file a build of that
// folder as OUT holds exclusively, so a build never reads a dataset that another build is
// replacing. Where the lock file cannot be made (a read-only parent), no build can replace the
// dataset either, and none is taken.
class ReadLock {
 public:
  static Result<std::unique_ptr<ReadLock>> acquire(const std::filesystem::path& dataset,
                                                   const OutputDirOptions& options);
  ~ReadLock();
  ReadLock(const ReadLock&) = delete;
  ReadLock& operator=(const ReadLock&) = delete;

 private:
  ReadLock() = default;
  int fd_ = -1;
};

class OutputDir {
 public:
  // Takes the lock (waiting or failing as asked), recovers an interrupted publish of OUT,
  // removes our stale staging folders and creates a fresh one. `out` is resolved first
  // (resolve_output_path); an OUT that is a symbolic link is refused.
  static Result<std::unique_ptr<OutputDir>> open(const std::filesystem::path& out,
                                                 const OutputDirOptions& options);
  ~OutputDir();  // removes the staging folder unless published; releases the lock
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;

  const std::filesystem::path& staging() const { return staging_; }
  // What recovery found and did, one sentence each (empty when nothing was interrupted).
  const std::vector<std::string>& recovered() const { return recovered_; }

  // Makes the staging folder OUT. An existing OUT is replaced only if `replace`; a crash at any
  // step leaves either the previous OUT or the new one after the next open() (see above).
  Status publish(bool replace);

 private:
  OutputDir() = default;
  Status recover();
  Status publish_steps(bool replace);
  Status remove_ours(const std::filesystem::path& dir);

  std::filesystem::path out_, parent_, staging_, journal_;
  std::string name_;
  std::vector<std::filesystem::path> protect_;
  std::vector<std::string> recovered_;
  int lock_fd_ = -1;
  bool published_ = false;
};

}  // namespace r3dm
