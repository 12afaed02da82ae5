#pragma once
// Diagnostics of the manifest front end: every problem with its source position, rendered
// like a compiler's ("path:line:col: error: message", the source line, a caret).
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace r3dm {

// A source file held in memory for positions and for quoting lines in diagnostics.
struct SourceFile {
  std::string path;  // as given by the user (printed in diagnostics)
  std::string text;
  // The 1-based line `line` without its newline; "" when out of range. O(log lines): the
  // line starts are indexed on first use (set `text` before asking).
  std::string line_text(int line) const;

 private:
  // Line start offsets, built once; copies start without one.
  struct LineIndex {
    LineIndex() = default;
    LineIndex(const LineIndex&) {}
    LineIndex& operator=(const LineIndex&) { return *this; }
    mutable std::mutex mutex;
    mutable std::vector<size_t> starts;
  } index_;
};

// A position in a source: 1-based line and column (column counts bytes); 0 = unknown.
struct Loc {
  std::shared_ptr<const SourceFile> file;
  int line = 0;
  int col = 0;
};

// The column as a reader counts it: the characters (UTF-8 code points) before the position on
// its line, plus 1 (what rustc prints, and what the caret lines up with); Loc.col itself counts
// bytes, which is what the readers find positions by. l.col when the line is not known.
int char_column(const Loc& l);

// A byte column of `line` from a character column (char_column's inverse): what a parser that
// counts code points (toml++) reports, as a Loc's column.
int byte_column(const std::string& line, int char_col);

// "; so are 299 more of its 300 points" ("; so is 1 more ..."), "" when `bad` <= 1: how many
// more of a list are wrong like the one an error names (one error per ring, not one per point).
std::string more_like_it(size_t bad, size_t total, const std::string& things);

enum class Severity { kError, kWarning, kNote };

struct Diagnostic {
  Severity severity = Severity::kError;
  Loc loc;
  std::string message;
};

class Diagnostics {
 public:
  void error(const Loc& loc, std::string message);
  void warning(const Loc& loc, std::string message);
  void note(const Loc& loc, std::string message);
  bool has_errors() const { return errors_ > 0; }
  size_t error_count() const { return errors_; }
  size_t warning_count() const { return warnings_; }
  const std::vector<Diagnostic>& all() const { return list_; }
  // Diagnostics in source order (stable for equal positions), each with line and caret.
  std::string render() const;
  void append(const Diagnostics& other);

 private:
  std::vector<Diagnostic> list_;
  size_t errors_ = 0, warnings_ = 0;
};

// Reads a manifest into a SourceFile (a regular file within the manifest size limit, see
// runtime/input_file.h); nullptr and an error message naming the file otherwise.
std::shared_ptr<const SourceFile> read_source(const std::string& path, std::string* error);

}  // namespace r3dm
