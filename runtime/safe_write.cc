#include "runtime/safe_write.h"

#include <fcntl.h>
#include <stdio.h>  // renameat2
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>

namespace r3dm {

namespace fs = std::filesystem;

namespace {

struct FaultConfig {
  long at = 0;  // 0: no fault
  bool kill = false;
};

const FaultConfig& fault_config() {
  static const FaultConfig c = [] {
    FaultConfig f;
    if (const char* s = std::getenv("R3DM_FAULT")) {
      char* end = nullptr;
      f.at = std::strtol(s, &end, 10);
      f.kill = end && std::strcmp(end, ":kill") == 0;
    }
    return f;
  }();
  return c;
}

std::atomic<long> g_steps{0};

// A name no other writer (thread or process) uses: pid and a per-process counter.
fs::path temp_beside(const fs::path& file) {
  static std::atomic<unsigned long> counter{0};
  fs::path t = file;
  t += ".r3dm-tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter.fetch_add(1));
  return t;
}

}  // namespace

std::string write_error(int err, const fs::path& file) {
  if (err == ENOSPC) return "no space left on device writing " + file.string();
  if (err == EDQUOT) return "disk quota exceeded writing " + file.string();
  if (err == EIO) return "I/O error writing " + file.string();
  return "cannot write " + file.string() + ": " + std::strerror(err);
}

Status fault_point(const char* what, const fs::path& file) {
  const FaultConfig& c = fault_config();
  if (c.at <= 0) return {};
  const long n = g_steps.fetch_add(1) + 1;
  if (n != c.at) return {};
  if (c.kill) std::_Exit(137);
  return Status::error(write_error(ENOSPC, file) + " (injected fault at step " + std::to_string(n) +
                       ", " + what + ")");
}

Status write_file_atomic(const fs::path& file, std::string_view bytes) {
  const fs::path tmp = temp_beside(file);
  if (Status s = fault_point("write", file); !s.ok()) return s;
  // O_EXCL: the temporary name is new; nothing existing (a link into a source) is opened.
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) return Status::error(write_error(errno, file));
  auto fail = [&](int err) {
    ::close(fd);
    ::unlink(tmp.c_str());
    return Status::error(write_error(err, file));
  };
  for (size_t done = 0; done < bytes.size();) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return fail(n < 0 ? errno : EIO);
    done += size_t(n);
  }
  if (Status s = fault_point("fsync", file); !s.ok()) {
    ::close(fd);
    ::unlink(tmp.c_str());
    return s;
  }
  if (::fsync(fd) != 0) return fail(errno);
  if (::close(fd) != 0) {
    ::unlink(tmp.c_str());
    return Status::error(write_error(errno, file));
  }
  if (Status s = rename_path(tmp, file); !s.ok()) {
    ::unlink(tmp.c_str());
    return s;
  }
  return {};
}

Status rename_path(const fs::path& from, const fs::path& to) {
  if (Status s = fault_point("rename", to); !s.ok()) return s;
  if (::rename(from.c_str(), to.c_str()) != 0)
    return Status::error("cannot rename " + from.string() + " to " + to.string() + ": " +
                         std::strerror(errno));
  return {};
}

Status exchange_paths(const fs::path& a, const fs::path& b, bool* swapped) {
  *swapped = false;
  if (Status s = fault_point("rename", b); !s.ok()) return s;
  if (::renameat2(AT_FDCWD, a.c_str(), AT_FDCWD, b.c_str(), RENAME_EXCHANGE) == 0) {
    *swapped = true;
    return {};
  }
  if (errno == EINVAL || errno == ENOSYS || errno == ENOTSUP) return {};  // (not here: rename)
  return Status::error("cannot swap " + a.string() + " and " + b.string() + ": " +
                       std::strerror(errno));
}

Status fsync_dir(const fs::path& dir) {
  if (Status s = fault_point("fsync", dir); !s.ok()) return s;
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return Status::error("cannot open " + dir.string() + ": " + std::strerror(errno));
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0) return Status::error(write_error(err, dir));
  return {};
}

}  // namespace r3dm
