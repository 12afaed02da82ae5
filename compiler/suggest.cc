#include "compiler/suggest.h"

#include <algorithm>

namespace r3dm {

size_t edit_distance(std::string_view a, std::string_view b) {
  // Three rows of the optimal string alignment matrix: the one before last for transpositions.
  std::vector<size_t> prev2(b.size() + 1), prev(b.size() + 1), row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      row[j] =
          std::min({prev[j] + 1, row[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        row[j] = std::min(row[j], prev2[j - 2] + 1);  // two neighbours swapped: one typo
    }
    std::swap(prev2, prev), std::swap(prev, row);
  }
  return prev[b.size()];
}

std::string suggest(std::string_view word, const std::vector<std::string>& candidates) {
  const size_t limit = std::max<size_t>(1, word.size() / 3);
  size_t best = limit + 1;
  std::string out;
  for (const std::string& c : candidates) {
    const size_t d = edit_distance(word, c);
    if (d < best) best = d, out = c;
  }
  return out;
}

}  // namespace r3dm
