#include "runtime/ply_check.h"

#include <charconv>
#include <sstream>

#include "runtime/input_file.h"

namespace r3dm {

Status check_ply_file(const std::string& path) {
  auto text = read_input_file(path, InputKind::kModel);
  if (!text.ok()) return text.status();
  const std::string& t = *text;
  const size_t end = t.find("end_header");
  if (t.compare(0, 3, "ply") != 0 || end == std::string::npos)
    return Status::error(path + ":1: not a PLY file (no 'ply' ... 'end_header' header)");
  const size_t body =
      t.size() -
      std::min(t.size(), t.find('\n', end) == std::string::npos ? t.size() : t.find('\n', end) + 1);
  std::istringstream header(t.substr(0, end));
  int line = 0;
  unsigned long long total = 0;
  for (std::string l; std::getline(header, l);) {
    ++line;
    std::istringstream w(l);
    std::string word, name, count;
    w >> word;
    if (word != "element") continue;
    w >> name >> count;
    unsigned long long n = 0;
    auto [p, ec] = std::from_chars(count.data(), count.data() + count.size(), n);
    if (ec != std::errc() || p != count.data() + count.size())
      return Status::error(path + ":" + std::to_string(line) + ": element '" + name +
                           "' has no valid count ('" + count + "')");
    total += n;
    // Every element takes at least one byte (binary) or two (ASCII: a digit and a separator).
    if (n > body || total > body)
      return Status::error(path + ":" + std::to_string(line) + ": element '" + name + "' claims " +
                           count + " entries, more than the " + std::to_string(body) +
                           " bytes after the header can hold");
  }
  return Status();
}

}  // namespace r3dm
