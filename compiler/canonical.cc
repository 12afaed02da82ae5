#include "compiler/canonical.h"

#include <sstream>
#include <vector>

namespace r3dm {

namespace {
std::string rtrim(std::string s) {
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.pop_back();
  return s;
}
}  // namespace

std::string strip_comments(const SyntaxTree& tree) {
  const std::string& text = tree.source->text;
  std::vector<std::string> lines;
  std::vector<bool> had_comment;
  if (tree.syntax == "toml") {
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);) lines.push_back(l), had_comment.push_back(false);
    for (const Loc& c : tree.comments)
      if (c.line >= 1 && size_t(c.line) <= lines.size()) {
        lines[size_t(c.line - 1)] = lines[size_t(c.line - 1)].substr(0, size_t(c.col - 1));
        had_comment[size_t(c.line - 1)] = true;
      }
  } else {
    std::string t;
    std::vector<int> marks;  // lines touched by a comment
    int line = 1;
    for (size_t i = 0; i < text.size();) {
      if (text.compare(i, 4, "<!--") == 0) {
        const size_t end = text.find("-->", i + 4);
        const size_t stop = end == std::string::npos ? text.size() : end + 3;
        for (size_t k = i; k < stop; ++k)
          if (text[k] == '\n') t += '\n', marks.push_back(line), ++line;
        marks.push_back(line);
        i = stop;
        continue;
      }
      if (text[i] == '\n') ++line;
      t += text[i++];
    }
    std::istringstream in(t);
    for (std::string l; std::getline(in, l);) lines.push_back(l), had_comment.push_back(false);
    for (int m : marks)
      if (m >= 1 && size_t(m) <= lines.size()) had_comment[size_t(m - 1)] = true;
  }
  std::string out;
  for (size_t i = 0; i < lines.size(); ++i) {
    const std::string l = rtrim(lines[i]);
    if (had_comment[i] && l.find_first_not_of(" \t") == std::string::npos) continue;
    out += l + "\n";
  }
  return out;
}

}  // namespace r3dm
