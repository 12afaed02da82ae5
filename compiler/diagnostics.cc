#include "compiler/diagnostics.h"

#include <algorithm>
#include <sstream>

#include "runtime/input_file.h"

namespace r3dm {

std::string SourceFile::line_text(int line) const {
  if (line < 1) return "";
  size_t pos = 0;
  {
    std::lock_guard<std::mutex> lock(index_.mutex);
    if (index_.starts.empty()) {
      index_.starts.push_back(0);
      for (size_t i = 0; i < text.size(); ++i)
        if (text[i] == '\n') index_.starts.push_back(i + 1);
    }
    if (size_t(line) > index_.starts.size()) return "";
    pos = index_.starts[size_t(line) - 1];
  }
  if (pos > text.size()) return "";
  size_t end = text.find('\n', pos);
  std::string s = text.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
  if (!s.empty() && s.back() == '\r') s.pop_back();
  return s;
}

void Diagnostics::error(const Loc& loc, std::string message) {
  list_.push_back({Severity::kError, loc, std::move(message)});
  ++errors_;
}
void Diagnostics::warning(const Loc& loc, std::string message) {
  list_.push_back({Severity::kWarning, loc, std::move(message)});
  ++warnings_;
}
void Diagnostics::note(const Loc& loc, std::string message) {
  list_.push_back({Severity::kNote, loc, std::move(message)});
}
void Diagnostics::append(const Diagnostics& o) {
  for (const Diagnostic& d : o.list_) list_.push_back(d);
  errors_ += o.errors_;
  warnings_ += o.warnings_;
}

std::string Diagnostics::render() const {
  // Notes stay right after the diagnostic they belong to: sort groups, not single entries.
  std::vector<std::vector<const Diagnostic*>> groups;
  for (const Diagnostic& d : list_) {
    if (d.severity == Severity::kNote && !groups.empty())
      groups.back().push_back(&d);
    else
      groups.push_back({&d});
  }
  auto key = [](const Diagnostic* d) {
    return std::make_tuple(d->loc.file ? d->loc.file->path : std::string(), d->loc.line,
                           d->loc.col);
  };
  std::stable_sort(groups.begin(), groups.end(),
                   [&](const auto& a, const auto& b) { return key(a[0]) < key(b[0]); });
  std::ostringstream o;
  for (const auto& g : groups) {
    for (const Diagnostic* d : g) {
      const char* sev = d->severity == Severity::kError     ? "error"
                        : d->severity == Severity::kWarning ? "warning"
                                                            : "note";
      if (d->loc.file) {
        o << d->loc.file->path;
        if (d->loc.line > 0) o << ":" << d->loc.line << ":" << std::max(d->loc.col, 1);
        o << ": ";
      }
      o << sev << ": " << d->message << "\n";
      if (d->loc.file && d->loc.line > 0) {
        std::string line = d->loc.file->line_text(d->loc.line);
        std::replace(line.begin(), line.end(), '\t', ' ');
        o << "  " << line << "\n";
        o << "  " << std::string(size_t(std::max(d->loc.col, 1) - 1), ' ') << "^\n";
      }
    }
  }
  return o.str();
}

std::shared_ptr<const SourceFile> read_source(const std::string& path, std::string* error) {
  auto text = read_input_file(path, InputKind::kManifest);
  if (!text.ok()) {
    if (error) *error = text.status().message();
    return nullptr;
  }
  auto sf = std::make_shared<SourceFile>();
  sf->path = path;
  sf->text = std::move(*text);
  return sf;
}

}  // namespace r3dm
