#pragma once
// Incremental builds hash every source file and every previous output file of the plan: at 100
// edits on the 1 km demo that was most of an incremental build. The hash cache remembers, per
// OUT, the SHA-256 of files by what stat(2) says of them, so that an unchanged file is not read
// again. It lives beside OUT (`.<name>.r3dm-hashes`, next to the `.<name>.r3dm-lock` lock file),
// never inside it: OUT stays byte-identical to a clean build.
//
// When a hash is trusted: only for the exact key (device, inode, size, mtime ns, ctime ns) it
// was recorded under; anything else is re-read. A key is recorded only when a later change of the
// file's bytes must change its mtime, i.e. the file's mtime is strictly older than a timestamp of
// the same file system taken before the bytes were seen (the "racy git" rule): the mtime of OUT's
// parent folder, which the build itself has just changed (other devices: the clock minus 2 s).
// Keys are taken again after the publish, because linking and unlinking (the build's hard links,
// the previous OUT removed) change a file's ctime; they are recorded only where device, inode,
// size and mtime are those seen when the bytes were read or written. What this cannot see: a
// writer that puts back the mtime (utimensat) while the build runs, or writes into the build's
// own staging folder within the clock tick of the build's write. A corrupt, foreign or hostile
// cache file is read as far as its lines are well formed; it can only name keys, never paths.
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace r3dm::exec {

struct StatKey {
  uint64_t dev = 0, ino = 0, size = 0;
  int64_t mtime = 0, ctime = 0;  // ns since the epoch
  bool operator<(const StatKey& o) const;
  bool operator==(const StatKey& o) const = default;
  bool same_file_and_bytes(const StatKey& o) const;  // all but ctime
};

// The key of `file` (after symbolic links); false if it is not a readable regular file.
bool stat_key(const std::filesystem::path& file, StatKey& key);

// The text of a cache (one fixed layout) and a text read back: malformed lines are skipped.
std::string hash_cache_text(const std::map<StatKey, std::string>& entries);
std::map<StatKey, std::string> parse_hash_cache(const std::string& text);

class HashCache {
 public:
  // The cache of the builds into `out` (the path the build publishes, resolved).
  explicit HashCache(const std::filesystem::path& out);
  // Takes the file system's timestamp for this build's reads and, with `read_file`, reads the
  // cache file. Never fails: a missing or unreadable cache is an empty one. Call after staging
  // exists (its creation is the timestamp).
  void load(bool read_file);
  // SHA-256 of `file` as sha256_file gives it ("" when unreadable), from the cache when the key
  // matches. Not thread-safe.
  std::string sha(const std::filesystem::path& file);
  // `written` was just written by this build with bytes of hash `sha`; it is published as `final`.
  void wrote(const std::filesystem::path& written, const std::filesystem::path& final,
             const std::string& sha);
  // After the publish: the keys of every file seen or written that are still true, written
  // atomically. Errors are ignored: the cache only saves time.
  void save();
  size_t hits() const { return hits_; }
  size_t misses() const { return misses_; }

 private:
  struct Seen {
    std::filesystem::path path;  // where the file is after the publish
    StatKey basis;               // what stat said when its bytes were read or written
    std::string sha;
    bool trusted;  // read from the cache, or read with a non-racy mtime
    bool written;  // racy-checked against the clock after the publish
  };
  bool older_than_clock(const StatKey& k, int64_t fs_now, uint64_t fs_dev) const;
  int64_t folder_clock(uint64_t& dev) const;

  std::filesystem::path file_, parent_;
  std::map<StatKey, std::string> entries_;
  std::vector<Seen> seen_;
  int64_t read_clock_ = 0;
  uint64_t clock_dev_ = 0;
  size_t hits_ = 0, misses_ = 0;
};

}  // namespace r3dm::exec
