#include "runtime/source_tree.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <vector>

#include "runtime/fsutil.h"
#include "runtime/safe_write.h"

namespace r3dm {

namespace fs = std::filesystem;

namespace {

// A copy into a new file (O_EXCL: `to` is new in a fresh staging folder, never an existing
// file), fsynced; errors say which side failed and why ("no space left on device writing
// <to>": std::filesystem::copy_file reported a full disk as an I/O error of the source).
Status copy_bytes(const fs::path& from, const fs::path& to) {
  const int in = ::open(from.c_str(), O_RDONLY | O_CLOEXEC);
  if (in < 0)
    return Status::error(from.string() + ": cannot read the source: " + std::strerror(errno));
  const int out = ::open(to.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (out < 0) {
    const int err = errno;
    ::close(in);
    return Status::error(write_error(err, to));
  }
  std::vector<char> buf(size_t(1) << 20);
  std::string failed;
  for (;;) {
    const ssize_t n = ::read(in, buf.data(), buf.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      failed = from.string() + ": cannot read the source: " + std::strerror(errno);
      break;
    }
    if (n == 0) break;
    for (ssize_t done = 0; done < n && failed.empty();) {
      const ssize_t w = ::write(out, buf.data() + done, size_t(n - done));
      if (w < 0 && errno == EINTR) continue;
      if (w <= 0)
        failed = write_error(w < 0 ? errno : EIO, to);
      else
        done += w;
    }
    if (!failed.empty()) break;
  }
  if (failed.empty() && ::fsync(out) != 0) failed = write_error(errno, to);
  ::close(in);
  if (::close(out) != 0 && failed.empty()) failed = write_error(errno, to);
  if (failed.empty()) return {};
  std::error_code ec;
  fs::remove(to, ec);
  return Status::error(failed);
}

}  // namespace

Status link_or_copy(const fs::path& from, const fs::path& to, LinkCounts& counts) {
  std::error_code ec;
  fs::create_directories(to.parent_path(), ec);
  if (Status s = fault_point("link", to); !s.ok()) return s;
  fs::create_hard_link(from, to, ec);
  if (!ec) {
    ++counts.linked;
    return {};
  }
  if (Status s = copy_bytes(from, to); !s.ok()) return s;
  ++counts.copied;
  return {};
}

Status link_untouched(const fs::path& src, const fs::path& staging,
                      const std::set<std::string>& skip, LinkCounts& counts) {
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(src, ec);
       it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (ec) break;
    // Lexically: a path computed through a symbolic link could name a place outside `staging`.
    const std::string rel = it->path().lexically_relative(src).generic_string();
    fs::path from = it->path();
    const fs::file_status ls = it->symlink_status(ec);
    if (fs::is_symlink(ls)) {
      const fs::path real = fs::canonical(from, ec);
      if (ec)
        return Status::input_error(from.string() +
                                   ": a broken symbolic link in the source dataset");
      if (!path_within(real, src))
        return Status::input_error(from.string() + ": a symbolic link to " + real.string() +
                                   ", outside the source dataset; copy the file in instead");
      if (fs::is_directory(real, ec))
        return Status::input_error(
            from.string() + ": a symbolic link to a folder; r3dm-edit follows links to files only");
      from = real;
    } else if (fs::is_directory(ls)) {
      continue;
    }
    if (!fs::is_regular_file(from, ec))
      return Status::input_error(from.string() + ": not a regular file (in the source dataset)");
    if (skip.count(rel)) continue;
    if (Status s = link_or_copy(from, staging / rel, counts); !s.ok()) return s;
  }
  if (ec) return Status::error(src.string() + ": cannot list the source dataset: " + ec.message());
  return {};
}

}  // namespace r3dm
