#include "runtime/fsutil.h"

#include <cctype>

namespace r3dm {

namespace fs = std::filesystem;

fs::path staging_path(const fs::path& out) {
  const fs::path abs = fs::absolute(out).lexically_normal();
  const fs::path name = abs.has_filename() ? abs.filename() : abs.parent_path().filename();
  const fs::path parent = abs.has_filename() ? abs.parent_path() : abs.parent_path().parent_path();
  return parent / ("." + name.string() + ".r3dm-staging");
}

Status prepare_staging(const fs::path& staging) {
  std::error_code ec;
  fs::remove_all(staging, ec);
  if (ec) return Status::error(staging.string() + ": cannot remove stale staging folder: " + ec.message());
  fs::create_directories(staging, ec);
  if (ec) return Status::error(staging.string() + ": cannot create: " + ec.message());
  return {};
}

Status publish(const fs::path& staging, const fs::path& out, bool replace) {
  std::error_code ec;
  const bool exists = fs::exists(out, ec);
  if (exists && !replace)
    return Status::error(out.string() + ": already exists; remove it or choose another --out");
  fs::path old;
  if (exists) {
    old = staging;
    old += ".old";
    fs::remove_all(old, ec);
    fs::rename(out, old, ec);
    if (ec) return Status::error(out.string() + ": cannot move the previous version aside: " + ec.message());
  }
  fs::rename(staging, out, ec);
  if (ec) {
    std::error_code ignored;
    if (exists) fs::rename(old, out, ignored);
    return Status::error(out.string() + ": cannot publish: " + ec.message());
  }
  if (exists) fs::remove_all(old, ec);
  return {};
}

bool path_within(const fs::path& inner, const fs::path& outer) {
  std::error_code ec;
  const fs::path a = fs::weakly_canonical(inner, ec), b = fs::weakly_canonical(outer, ec);
  auto ai = a.begin();
  for (auto bi = b.begin(); bi != b.end(); ++bi, ++ai) {
    if (bi->empty()) continue;
    if (ai == a.end() || *ai != *bi) return false;
  }
  return true;
}

std::string lowercase_extension(const fs::path& file) {
  std::string ext = file.extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

uint64_t tree_size(const fs::path& dir) {
  uint64_t n = 0;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec))
    if (it->is_regular_file(ec)) n += it->file_size(ec);
  return n;
}

}  // namespace r3dm
