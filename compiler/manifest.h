#pragma once
// The manifest model shared by both syntaxes: what validation produces and the resolver reads.
// Lengths are already in metres; coordinates are still in their CRS (resolved later).
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "compiler/diagnostics.h"
#include "compiler/edits/flatten.h"
#include "compiler/edits/model.h"
#include "compiler/edits/offset.h"
#include "compiler/edits/patch.h"

namespace r3dm {

// One edit of the manifest: what every kind has, and its kind's own keys (compiler/edits/). A
// kind is registered by adding its type to EditBody (CONTRIBUTING.md, "Adding an edit kind").
using EditBody = std::variant<FlattenEdit, OffsetEdit, ModelEdit, PatchEdit>;

struct Edit {
  std::string id;
  Loc loc;  // the edit's table
  bool enabled = true;
  std::string note;
  int64_t order = 0;
  size_t index = 0;  // position in the file
  EditBody body;

  const char* kind() const {
    return std::visit([](const auto& b) { return b.kKind; }, body);
  }
  template <class T>
  const T* as() const {
    return std::get_if<T>(&body);
  }
};

struct Manifest {
  std::string path;
  int64_t schema_version = 0;
  std::string name, description;
  std::string dataset;  // as written, resolved against the manifest folder
  std::string crs;
  std::string units = "m";
  bool allow_outside_paths = false;  // inputs may resolve outside the manifest's folder
  std::vector<Edit> edits;           // in application order (order, then file position)
  // SHA-256 of the canonical TOML form without `dataset` (where the source is, not what): the
  // same for any spelling, comment or syntax (TOML or XML) of the same content. Set by
  // load_manifest.
  std::string canonical_sha256;
};

}  // namespace r3dm
