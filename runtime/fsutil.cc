#include "runtime/fsutil.h"

#include <cctype>

namespace r3dm {

namespace fs = std::filesystem;

bool real_path_within(const fs::path& inner, const fs::path& outer) {
  if (outer.empty()) return false;
  auto ai = inner.begin();
  for (auto bi = outer.begin(); bi != outer.end(); ++bi) {
    if (bi->empty()) continue;  // a trailing separator
    if (ai == inner.end() || *ai != *bi) return false;
    ++ai;
  }
  return true;
}

bool path_within(const fs::path& inner, const fs::path& outer) {
  std::error_code ec;
  const fs::path a = fs::weakly_canonical(inner, ec), b = fs::weakly_canonical(outer, ec);
  return b.empty() || real_path_within(a, b);  // (an outer that does not resolve: as before)
}

fs::path dataset_around(const fs::path& p) {
  std::error_code ec;
  for (fs::path d = fs::weakly_canonical(fs::absolute(p), ec).parent_path(); !d.empty();
       d = d.parent_path()) {
    if (fs::exists(d / "dataset.xml", ec)) return d;
    if (d == d.root_path()) break;
  }
  return {};
}

std::string lowercase_extension(const fs::path& file) {
  std::string ext = file.extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

uint64_t tree_size(const fs::path& dir) {
  uint64_t n = 0;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
    if (it->is_regular_file(ec)) n += it->file_size(ec);
  return n;
}

}  // namespace r3dm
