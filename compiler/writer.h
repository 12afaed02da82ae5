#pragma once
// The canonical form of a manifest, in either syntax: declared key order, one table per edit,
// fixed number formatting, polygons one vertex pair per line. fmt writes it; git diffs of
// canonical manifests show only what changed.
#include <string>

#include "compiler/syntax.h"

namespace r3dm {

// Contract: `tree` validated without errors (every key declared, every value well typed).
std::string write_toml(const SyntaxTree& tree);
std::string write_xml(const SyntaxTree& tree);

// Shortest text that reads back as the same double; always has a '.' or an exponent.
std::string format_float(double v);

}  // namespace r3dm
