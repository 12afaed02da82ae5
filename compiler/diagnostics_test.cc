#include "compiler/diagnostics.h"

#include <gtest/gtest.h>

#include <sstream>

namespace r3dm {
namespace {

// The two lines under the message: the source excerpt and the caret line.
std::pair<std::string, std::string> excerpt(const std::string& line, int col) {
  auto src = std::make_shared<SourceFile>();
  src->path = "m.toml";
  src->text = "a = 1\n" + line + "\nb = 2\n";
  Diagnostics d;
  d.error(Loc{src, 2, col}, "bad");
  std::istringstream in(d.render());
  std::string head, text, caret;
  std::getline(in, head), std::getline(in, text), std::getline(in, caret);
  return {text, caret};
}

TEST(Diagnostics, ShortLinesAreShownWhole) {
  const auto [text, caret] = excerpt("polygon = [[1, 2], [3, 4]]", 13);
  EXPECT_EQ(text, "  polygon = [[1, 2], [3, 4]]");
  EXPECT_EQ(caret, "  " + std::string(12, ' ') + "^");
}

// A Loc counts bytes; the printed column and the caret count characters (UTF-8 code points), as
// toml++ and a reader do. byte_column is char_column's inverse, also past the line's end.
TEST(Diagnostics, ColumnsArePrintedInCharacters) {
  const std::string line = "note = \"\u00e9t\u00e9\"; x";  // (the ';' is the 13th character)
  const int semi = int(line.find(';')) + 1;
  EXPECT_EQ(semi, 15);
  EXPECT_EQ(byte_column(line, 13), semi);
  EXPECT_EQ(byte_column(line, 20), int(line.size()) + 1 + 4);  // (char 16: the end)
  auto src = std::make_shared<SourceFile>();
  src->path = "m.toml";
  src->text = line + "\n";
  EXPECT_EQ(char_column(Loc{src, 1, semi}), 13);
  EXPECT_EQ(char_column(Loc{src, 1, int(line.size()) + 1 + 4}), 20);
  const auto [text, caret] = excerpt(line, semi);
  EXPECT_EQ(caret, "  " + std::string(12, ' ') + "^");
}

TEST(Diagnostics, LongLinesAreShownAsAWindowAroundTheCaret) {
  // A 10 MB one-line manifest must not be echoed whole under every error.
  std::string line;
  for (int i = 0; line.size() < 10'000'000; ++i) line += std::to_string(i % 10);
  for (int col : {1, 50, 5'000'000, int(line.size()), int(line.size()) + 1}) {
    const auto [text, caret] = excerpt(line, col);
    EXPECT_LE(text.size(), 2 + 120 + 2 * 3u) << col;
    // The caret stands under the character at `col` ("…" is one column, three bytes).
    const size_t at = caret.size() - 1;
    ASSERT_EQ(caret.substr(0, at), std::string(at, ' '));
    const bool cut_left = text.compare(2, 3, "\u2026") == 0;
    const size_t byte = at - 2 + (cut_left ? 2 : 0) + 2;
    if (size_t(col) <= line.size()) {
      ASSERT_LT(byte, text.size()) << col;
      EXPECT_EQ(text[byte], line[size_t(col) - 1]) << col;
    }
    EXPECT_EQ(cut_left, col > 61) << col;
  }
}

}  // namespace
}  // namespace r3dm
