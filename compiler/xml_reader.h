#pragma once
// XML manifests (tinyxml2), in the R3DM descriptor's style, into the syntax tree. Element text
// is typed by the key declarations, so both syntaxes give the same tree.
#include "compiler/diagnostics.h"
#include "compiler/syntax.h"

namespace r3dm {

bool read_xml(std::shared_ptr<const SourceFile> source, SyntaxTree& out, Diagnostics& diags);

}  // namespace r3dm
