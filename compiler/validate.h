#pragma once
// Validation: from a syntax tree to the manifest model, reporting every problem at once, each
// where it is (unknown keys with "did you mean", types, ranges, ids, footprints, CRS, files).
#include <optional>
#include <string>

#include "compiler/diagnostics.h"
#include "compiler/keys.h"
#include "compiler/manifest.h"
#include "compiler/manifest_decl.h"
#include "compiler/syntax.h"

namespace r3dm {

struct ValidateOptions {
  bool allow_outside_paths = false;
};

// Checks a parsed manifest; the model is returned even with errors (for tools that want what
// could be read), so callers test diags.has_errors().
Manifest validate(const SyntaxTree& tree, const ValidateOptions& options, Diagnostics& diags);

// Keys declared and values well typed, and nothing more: no semantic check, no input file read.
// Enough for the canonical writers (writer.h), so `fmt --syntax-only` can format a manifest
// away from its inputs (git's textconv hands it a temporary copy). True when there is no error.
bool check_types(const SyntaxTree& tree, Diagnostics& diags);

// Reads a manifest file by extension (.toml or .xml) into a syntax tree. False on I/O or
// syntax errors (reported in diags).
bool parse_manifest_file(const std::string& path, SyntaxTree& tree, Diagnostics& diags);

// Parses and validates; true when there are no errors.
bool load_manifest(const std::string& path, const ValidateOptions& options, Diagnostics& diags,
                   Manifest& out, SyntaxTree* tree = nullptr);

}  // namespace r3dm
