#include "runtime/bounded_read.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <new>

namespace r3dm {

Result<std::string> read_file_bounded(const std::filesystem::path& file, uint64_t max_bytes) {
  // O_NONBLOCK: opening a FIFO must not wait for a writer; fstat then refuses it.
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) {
    if (errno == ENOENT || errno == ENOTDIR)
      return Status::input_error(file.string() + ": no such file");
    return Status::error(file.string() + ": cannot open: " + std::strerror(errno));
  }
  struct stat st {};
  std::string out;
  Status status;
  if (::fstat(fd, &st) != 0) {
    status = Status::error(file.string() + ": cannot stat: " + std::strerror(errno));
  } else if (S_ISDIR(st.st_mode)) {
    status = Status::input_error(file.string() + ": is a directory");
  } else if (!S_ISREG(st.st_mode)) {
    status = Status::input_error(file.string() + ": not a regular file");
  } else if (uint64_t(st.st_size) > max_bytes) {
    status = Status::input_error(file.string() + ": larger than " + std::to_string(max_bytes) +
                                 " bytes");
  } else {
    try {
      out.resize(size_t(st.st_size));
    } catch (const std::bad_alloc&) {
      ::close(fd);
      return Status::error(file.string() + ": out of memory while reading it");
    }
    size_t done = 0;
    while (done < out.size()) {
      const ssize_t n = ::read(fd, out.data() + done, out.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) {
        status = Status::error(file.string() + ": read failed: " + std::strerror(errno));
        break;
      }
      if (n == 0) break;  // shrank while reading
      done += size_t(n);
    }
    out.resize(done);
  }
  ::close(fd);
  if (!status.ok()) return status;
  return out;
}

}  // namespace r3dm
