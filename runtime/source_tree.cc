#include "runtime/source_tree.h"

#include "runtime/fsutil.h"
#include "runtime/safe_write.h"

namespace r3dm {

namespace fs = std::filesystem;

Status link_or_copy(const fs::path& from, const fs::path& to, LinkCounts& counts) {
  std::error_code ec;
  fs::create_directories(to.parent_path(), ec);
  if (Status s = fault_point("link", to); !s.ok()) return s;
  fs::create_hard_link(from, to, ec);
  if (!ec) {
    ++counts.linked;
    return {};
  }
  // copy_file without overwrite: `to` is new in a fresh staging folder, never an existing file.
  ec.clear();
  fs::copy_file(from, to, fs::copy_options::none, ec);
  if (ec)
    return Status::error(to.string() + ": cannot link or copy from the source: " + ec.message());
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
