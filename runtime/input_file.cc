#include "runtime/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <new>

#include "runtime/bounded_read.h"

namespace r3dm {

namespace fs = std::filesystem;

const char* input_limit_variable(InputKind kind) {
  switch (kind) {
    case InputKind::kManifest:
      return "R3DM_MAX_MANIFEST_MIB";
    case InputKind::kGeoJson:
      return "R3DM_MAX_GEOJSON_MIB";
    case InputKind::kModel:
      return "R3DM_MAX_MODEL_MIB";
  }
  return "";
}

namespace {

uint64_t default_mib(InputKind kind) {
  switch (kind) {
    case InputKind::kManifest:
      return 64;
    case InputKind::kGeoJson:
      return 256;
    case InputKind::kModel:
      return 2048;
  }
  return 0;
}

const char* kind_name(InputKind kind) {
  switch (kind) {
    case InputKind::kManifest:
      return "manifests";
    case InputKind::kGeoJson:
      return "GeoJSON files";
    case InputKind::kModel:
      return "model files";
  }
  return "";
}

std::string mib_text(uint64_t bytes) {
  const uint64_t mib = bytes >> 20;
  return mib % 1024 == 0 && mib >= 1024 ? std::to_string(mib / 1024) + " GiB"
                                        : std::to_string(mib) + " MiB";
}

const char* type_name(mode_t m) {
  if (S_ISDIR(m)) return "a directory";
  if (S_ISFIFO(m)) return "a FIFO";
  if (S_ISCHR(m)) return "a character device";
  if (S_ISBLK(m)) return "a block device";
  if (S_ISSOCK(m)) return "a socket";
  return "not a plain file";
}

}  // namespace

uint64_t input_limit(InputKind kind) {
  if (const char* v = std::getenv(input_limit_variable(kind)); v && *v) {
    char* end = nullptr;
    const unsigned long long mib = std::strtoull(v, &end, 10);
    if (end && *end == 0 && mib > 0 && mib < (1ull << 40)) return uint64_t(mib) << 20;
  }
  return default_mib(kind) << 20;
}

Status check_input_file(const std::string& path, InputKind kind) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    if (errno == ENOENT) return Status::error(path + ": does not exist");
    return Status::error(path + ": cannot read (" + std::strerror(errno) + ")");
  }
  if (S_ISDIR(st.st_mode)) return Status::error(path + ": is a directory");
  if (!S_ISREG(st.st_mode))
    return Status::error(path + ": is not a regular file (" + type_name(st.st_mode) + ")");
  const uint64_t limit = input_limit(kind);
  if (uint64_t(st.st_size) > limit)
    return Status::error(path + ": is " + std::to_string(uint64_t(st.st_size)) +
                         " bytes, over the " + mib_text(limit) + " limit for " + kind_name(kind) +
                         " (set " + input_limit_variable(kind) + " to raise it)");
  return Status();
}

Result<std::string> read_input_file(const std::string& path, InputKind kind) {
  if (Status s = check_input_file(path, kind); !s.ok()) return s;
  // The read itself re-checks what it opened (a file swapped for a FIFO since the check is
  // refused, not waited on) and reads no more than the limit.
  return read_file_bounded(path, input_limit(kind));
}

fs::path real_path(const fs::path& path) {
  std::error_code ec;
  fs::path p = fs::absolute(path, ec);
  if (ec) p = path;
  fs::path c = fs::weakly_canonical(p, ec);
  return ec ? p.lexically_normal() : c;
}

bool is_inside(const fs::path& p, const fs::path& root) {
  const fs::path rel = p.lexically_relative(root);
  if (rel.empty()) return false;
  if (rel == ".") return true;
  return *rel.begin() != "..";
}

}  // namespace r3dm
