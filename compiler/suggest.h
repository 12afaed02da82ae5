#pragma once
// "Did you mean": the closest known word to a misspelt one.
#include <string>
#include <string_view>
#include <vector>

namespace r3dm {

// Edit distance: insert, delete, substitute, and swap two neighbours ("blned" for "blend", the
// commonest typo), each cost 1 (optimal string alignment).
size_t edit_distance(std::string_view a, std::string_view b);

// The candidate closest to `word` if it is close enough to be a plausible typo
// (distance <= max(1, |word| / 3)); "" otherwise. Ties go to the earlier candidate.
std::string suggest(std::string_view word, const std::vector<std::string>& candidates);

}  // namespace r3dm
