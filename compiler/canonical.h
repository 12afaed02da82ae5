#pragma once
// fmt's comparison: a source is canonical when, comments aside, it equals the canonical form.
#include <string>

#include "compiler/syntax.h"

namespace r3dm {

// The source text without its comments (TOML '#...' and XML '<!-- -->'), with the lines that
// held only a comment removed and trailing blanks trimmed.
std::string strip_comments(const SyntaxTree& tree);

}  // namespace r3dm
