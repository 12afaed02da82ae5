#include "runtime/exec/hash_cache.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <tuple>

#include "runtime/bounded_read.h"
#include "runtime/safe_write.h"
#include "runtime/sha256.h"

namespace r3dm::exec {

namespace fs = std::filesystem;

namespace {

constexpr const char* kHeader = "r3dm-edit hash cache 1\n";
constexpr uint64_t kMaxCacheBytes = uint64_t(1) << 30;
// Other devices than OUT's have no timestamp of their own here: the clock, with a margin for
// coarse (FAT: 2 s) file system timestamps.
constexpr int64_t kOtherDeviceMargin = 2'000'000'000;

int64_t ns(const struct timespec& t) { return int64_t(t.tv_sec) * 1'000'000'000 + t.tv_nsec; }

StatKey key_of(const struct stat& st) {
  return {uint64_t(st.st_dev), uint64_t(st.st_ino), uint64_t(st.st_size), ns(st.st_mtim),
          ns(st.st_ctim)};
}

bool is_sha(const std::string& s) {
  if (s.size() != 64) return false;
  for (char c : s)
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
  return true;
}

// sha256_file, with the key fstat gives before and after the read: equal keys mean the bytes
// hashed are those of the key (a write in between would have moved mtime, for a non-racy one).
std::string hash_with_key(const fs::path& file, StatKey& before, bool& stable) {
  stable = false;
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) return "";
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) return ::close(fd), "";
  before = key_of(st);
  Sha256 s;
  static thread_local char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return ::close(fd), "";
    if (n == 0) break;
    s.update(buf, size_t(n));
  }
  stable = ::fstat(fd, &st) == 0 && key_of(st) == before;
  ::close(fd);
  return s.hex();
}

}  // namespace

bool StatKey::operator<(const StatKey& o) const {
  return std::tie(dev, ino, size, mtime, ctime) < std::tie(o.dev, o.ino, o.size, o.mtime, o.ctime);
}

bool StatKey::same_file_and_bytes(const StatKey& o) const {
  return dev == o.dev && ino == o.ino && size == o.size && mtime == o.mtime;
}

bool stat_key(const fs::path& file, StatKey& key) {
  struct stat st {};
  if (::stat(file.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return false;
  key = key_of(st);
  return true;
}

std::string hash_cache_text(const std::map<StatKey, std::string>& entries) {
  std::string t = kHeader;
  char line[200];
  for (const auto& [k, sha] : entries) {
    std::snprintf(line, sizeof line, "%llu %llu %llu %lld %lld ", (unsigned long long)k.dev,
                  (unsigned long long)k.ino, (unsigned long long)k.size, (long long)k.mtime,
                  (long long)k.ctime);
    t += line + sha + "\n";
  }
  return t;
}

std::map<StatKey, std::string> parse_hash_cache(const std::string& text) {
  std::map<StatKey, std::string> out;
  if (text.rfind(kHeader, 0) != 0) return out;  // another layout: nothing of it is read
  std::istringstream in(text.substr(std::string(kHeader).size()));
  for (std::string line; std::getline(in, line);) {
    unsigned long long dev, ino, size;
    long long mtime, ctime;
    char sha[65] = {}, extra = 0;
    if (std::sscanf(line.c_str(), "%llu %llu %llu %lld %lld %64s %c", &dev, &ino, &size, &mtime,
                    &ctime, sha, &extra) != 6 ||
        !is_sha(sha))
      continue;
    out[StatKey{dev, ino, size, mtime, ctime}] = sha;
  }
  return out;
}

HashCache::HashCache(const fs::path& out)
    : file_(out.parent_path() / ("." + out.filename().string() + ".r3dm-hashes")),
      parent_(out.parent_path()) {}

int64_t HashCache::folder_clock(uint64_t& dev) const {
  struct stat st {};
  if (::stat(parent_.c_str(), &st) != 0) return dev = 0, 0;
  dev = uint64_t(st.st_dev);
  return ns(st.st_mtim);
}

bool HashCache::older_than_clock(const StatKey& k, int64_t fs_now, uint64_t fs_dev) const {
  if (fs_dev != 0 && k.dev == fs_dev) return k.mtime < fs_now;
  const int64_t now = std::chrono::duration_cast<std::chrono::nanoseconds>(
                          std::chrono::system_clock::now().time_since_epoch())
                          .count();
  return k.mtime < now - kOtherDeviceMargin;
}

void HashCache::load(bool read_file) {
  // The folder's mtime is the staging folder's creation, this build's, before any read here.
  read_clock_ = folder_clock(clock_dev_);
  std::error_code ec;
  if (!read_file || !fs::is_regular_file(file_, ec)) return;
  if (auto text = read_file_bounded(file_, kMaxCacheBytes); text.ok())
    entries_ = parse_hash_cache(*text);
}

std::string HashCache::sha(const fs::path& file) {
  StatKey k;
  if (stat_key(file, k))
    if (auto it = entries_.find(k); it != entries_.end()) {
      ++hits_;
      seen_.push_back({file, k, it->second, true, false});
      return it->second;
    }
  ++misses_;
  bool stable = false;
  std::string h = hash_with_key(file, k, stable);
  if (!h.empty())
    seen_.push_back({file, k, h, stable && older_than_clock(k, read_clock_, clock_dev_), false});
  return h;
}

void HashCache::wrote(const fs::path& written, const fs::path& final, const std::string& sha) {
  StatKey k;
  if (!sha.empty() && stat_key(written, k)) seen_.push_back({final, k, sha, true, true});
}

void HashCache::save() {
  uint64_t dev = 0;
  const int64_t clock = folder_clock(dev);  // the publish's renames: after every write
  std::map<StatKey, std::string> keep;
  for (const Seen& s : seen_) {
    StatKey now;
    if (!s.trusted || !stat_key(s.path, now) || !now.same_file_and_bytes(s.basis)) continue;
    if (s.written && !older_than_clock(s.basis, clock, dev)) continue;  // racy: read it next time
    keep[now] = s.sha;
  }
  // Leftovers of a write of ours that was killed: plain files with our temporary name only.
  std::error_code ec;
  const std::string tmp = file_.filename().string() + ".r3dm-tmp-";
  for (fs::directory_iterator it(parent_, ec), end; !ec && it != end; it.increment(ec))
    if (it->path().filename().string().rfind(tmp, 0) == 0 &&
        fs::is_regular_file(it->symlink_status(ec)))
      fs::remove(it->path(), ec);
  (void)write_file_atomic(file_, hash_cache_text(keep));
}

}  // namespace r3dm::exec
