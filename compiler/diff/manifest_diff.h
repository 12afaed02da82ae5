#pragma once
// The manifest-level diff of two manifests (what `r3dm-edit diff` reports without a dataset).
// Both manifests are read in their canonical form (fmt's), so comments, key order, spelling of
// numbers and the syntax (TOML or XML) are never a change. Edits are matched by id and compared
// key by key, generically over the key declarations: a new edit kind needs nothing here.
// docs/diff-format.md describes the statuses and the JSON form.
#include <map>
#include <string>
#include <vector>

#include "compiler/diagnostics.h"
#include "compiler/syntax.h"

namespace r3dm {

enum class EditStatus { kAdded, kRemoved, kChanged, kUnchanged, kReordered };
const char* status_name(EditStatus s);  // "added", ...

// One key that differs: "" = absent on that side. Values are in canonical TOML spelling;
// point lists are summarised ("[4 points]"), their geometry is in FootprintChange.
struct KeyChange {
  std::string key;  // dotted path inside the edit: "blend", "footprint.polygon"
  std::string old_value, new_value;
};

// A footprint table (any key declared as a footprint) on both sides, in the manifest's CRS.
struct FootprintChange {
  std::string key;  // "footprint"
  bool has_old = false, has_new = false;
  double area_old = 0, area_new = 0;  // square CRS units (m² for projected CRSs)
  size_t vertices_old = 0, vertices_new = 0;
  size_t vertices_added = 0, vertices_removed = 0;  // by coordinates (1e-6 units)
  double hausdorff = 0;                             // the largest displacement of the outline
  std::string error;  // why the geometry could not be read ("" = fine)
};

// A file named by a path key (GeoJSON, model, patch extract), compared by content.
struct FileChange {
  std::string key;                     // "footprint.geojson", "source"
  std::string old_path, new_path;      // as written in the manifest ("" = absent)
  std::string old_sha256, new_sha256;  // "" when absent or unreadable
  bool content_changed = false;
};

struct EditDiff {
  std::string id, kind;  // kind of the new side (the old one when removed)
  EditStatus status = EditStatus::kUnchanged;
  bool moved = false;                // application order changed (also for a changed edit)
  std::string old_where, new_where;  // "file:line:col" of the edit's table, as labelled
  std::vector<KeyChange> changes;    // sorted by key; for added/removed every key
  std::vector<FootprintChange> footprints;
  std::vector<FileChange> files;  // only those whose path or content differs
};

struct ManifestDiff {
  std::string old_label, new_label;
  std::vector<KeyChange> manifest_changes;  // top-level keys and defaults ("defaults.blend")
  std::vector<EditDiff> edits;  // new application order, then removed edits in old order
  size_t count(EditStatus s) const;
  bool empty() const;  // nothing at all differs
};

// A manifest to compare: `path` is the file read (a materialized temporary copy for git
// revisions), `label` what messages and the report call it ("HEAD~1:edits/city.toml").
struct ManifestSide {
  std::string path, label;
};

// Loads and validates both manifests (diagnostics in `diags`, paths shown by their labels) and
// compares them. False when either has errors.
bool diff_manifests(const ManifestSide& old_side, const ManifestSide& new_side, Diagnostics& diags,
                    ManifestDiff& out);

// Every file a validated manifest names by a path key (GeoJSON, model, patch extract), found
// through the key declarations: path as written -> the file, resolved against its folder.
std::map<std::string, std::string> manifest_input_files(const SyntaxTree& tree);

}  // namespace r3dm
