#pragma once
// TOML manifests (toml++) into the syntax tree, with positions and comment locations.
#include "compiler/diagnostics.h"
#include "compiler/syntax.h"

namespace r3dm {

// Parses a TOML source. A syntax error is reported at its position and yields false.
bool read_toml(std::shared_ptr<const SourceFile> source, SyntaxTree& out, Diagnostics& diags);

}  // namespace r3dm
