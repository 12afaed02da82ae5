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

namespace {

bool continuation(char c) { return (static_cast<unsigned char>(c) & 0xC0) == 0x80; }

// Characters (UTF-8 code points) in line[from, to).
size_t chars_in(const std::string& line, size_t from, size_t to) {
  size_t n = 0;
  for (size_t i = from; i < to && i < line.size(); ++i) n += !continuation(line[i]);
  return n + (to > line.size() ? to - std::max(from, line.size()) : 0);
}

}  // namespace

int char_column(const Loc& l) {
  if (!l.file || l.line < 1 || l.col < 1) return l.col;
  return int(chars_in(l.file->line_text(l.line), 0, size_t(l.col - 1))) + 1;
}

int byte_column(const std::string& line, int char_col) {
  size_t i = 0;
  for (int c = 1; c < char_col; ++c) {
    if (i >= line.size()) return int(line.size()) + 1 + (char_col - c);  // (past the end)
    ++i;
    while (i < line.size() && continuation(line[i])) ++i;
  }
  return int(i) + 1;
}

std::string more_like_it(size_t bad, size_t total, const std::string& things) {
  if (bad <= 1) return "";
  return (bad == 2 ? "; so is 1 more" : "; so are " + std::to_string(bad - 1) + " more") +
         " of its " + std::to_string(total) + " " + things;
}

namespace {

// The part of a source line shown under a diagnostic: the whole line when it is short, else
// kWindow bytes around the caret with "…" where text was cut (a 62 MB one-line manifest must not
// be echoed once per error). `col` counts bytes (Loc); `caret` is the caret's display column
// (0-based, in characters) in the result.
constexpr size_t kWindow = 120;

std::string line_window(const std::string& line, int col, size_t& caret) {
  const size_t at = size_t(std::max(col, 1) - 1);
  if (line.size() <= kWindow) {
    caret = chars_in(line, 0, at);
    return line;
  }
  size_t start = at > kWindow / 2 ? at - kWindow / 2 : 0;
  if (start + kWindow > line.size()) start = line.size() > kWindow ? line.size() - kWindow : 0;
  size_t end = std::min(line.size(), start + kWindow);
  // Whole UTF-8 characters only: never start or stop inside one.
  while (start > 0 && start < line.size() && continuation(line[start])) --start;
  while (end < line.size() && continuation(line[end])) ++end;
  std::string out;
  if (start > 0) out += "\u2026";
  out += line.substr(start, end - start);
  if (end < line.size()) out += "\u2026";
  caret = chars_in(line, start, at) + (start > 0 ? 1 : 0);
  return out;
}

}  // namespace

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
  // The first kShown problems in source order: one mistake repeated (a key misspelt in 5000
  // edits by a search and replace) must not bury the terminal; the count line after the render
  // still says how many there are.
  constexpr size_t kShown = 50;
  size_t errors_left = errors_, warnings_left = warnings_;
  for (size_t gi = 0; gi < groups.size(); ++gi) {
    const auto& g = groups[gi];
    if (gi == kShown) {
      o << "note: " << errors_left << " more error(s) and " << warnings_left
        << " more warning(s) not shown; the first " << kShown << " problems are above\n";
      break;
    }
    if (g[0]->severity == Severity::kError && errors_left > 0) --errors_left;
    if (g[0]->severity == Severity::kWarning && warnings_left > 0) --warnings_left;
    for (const Diagnostic* d : g) {
      const char* sev = d->severity == Severity::kError     ? "error"
                        : d->severity == Severity::kWarning ? "warning"
                                                            : "note";
      if (d->loc.file) {
        o << d->loc.file->path;
        if (d->loc.line > 0) o << ":" << d->loc.line << ":" << std::max(char_column(d->loc), 1);
        o << ": ";
      }
      o << sev << ": " << d->message << "\n";
      if (d->loc.file && d->loc.line > 0) {
        size_t caret = 0;
        std::string line = line_window(d->loc.file->line_text(d->loc.line), d->loc.col, caret);
        std::replace(line.begin(), line.end(), '\t', ' ');
        o << "  " << line << "\n";
        o << "  " << std::string(caret, ' ') << "^\n";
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
