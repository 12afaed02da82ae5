#pragma once
// What edit kinds see while they validate and lower one edit: diagnostics, the manifest's
// folder, unit and CRS, the defaults table, and typed getters for already type-checked keys.
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "compiler/diagnostics.h"
#include "compiler/keys.h"
#include "compiler/manifest.h"
#include "compiler/syntax.h"
#include "runtime/edit_enums.h"
#include "runtime/input_file.h"

namespace r3dm {

struct GeoJsonFile;  // a GeoJSON footprint file as read once (footprint_geojson.cc)

struct ValidateContext {
  Diagnostics& diags;
  std::string manifest_dir;
  bool allow_outside_paths = false;
  double length_factor = 1.0;  // metres per manifest length unit
  std::string crs;             // manifest crs ("" if absent or invalid)
  bool crs_geographic = false;
  bool crs_valid = false;
  bool crs_given = false;  // a crs key exists (even if invalid: no cascades)
  const SNode* defaults = nullptr;
  // Each GeoJSON file the footprints name, read once by its path: a city's thousands of edits
  // each select one feature of the same file.
  std::map<std::string, std::shared_ptr<const GeoJsonFile>> geojson_files;

  // The value of `key` in `t`, else in defaults when `inherit`; nullptr if absent.
  const SNode* lookup(const SNode& t, const char* key, bool inherit = false) const;
  // Typed getters for keys that validation has already type-checked: the fallback when absent or
  // bad.
  double number(const SNode& t, const char* key, double fallback, bool inherit = false) const;
  double length(const SNode& t, const char* key, double fallback, bool inherit = false) const;
  std::string string(const SNode& t, const char* key, const std::string& fallback,
                     bool inherit = false) const;
  bool boolean(const SNode& t, const char* key, bool fallback) const;
  // The same, by declaration: the fallback is the key's declared default.
  double number(const SNode& t, const KeyDecl& k, bool inherit = false) const {
    return number(t, k.name.c_str(), k.def.number, inherit);
  }
  double length(const SNode& t, const KeyDecl& k, bool inherit = false) const {
    return length(t, k.name.c_str(), k.def.number, inherit);
  }
  // A kChoice key as its enum; `fallback` when absent (keys whose default depends on others).
  template <class E>
  E choice(const SNode& t, const KeyDecl& k, E fallback, bool inherit = false) const {
    return parse_word<E>(string(t, k.name.c_str(), "", inherit)).value_or(fallback);
  }
  template <class E>
  E choice(const SNode& t, const KeyDecl& k, bool inherit = false) const {
    return choice(t, k, parse_word<E>(k.def.word).value(), inherit);
  }
  // A file named by a kPath key: resolved against the manifest folder, refused when it or its
  // real path (symlinks followed) leaves the folder (unless allowed), when it is not a regular
  // file, or when it is over the size limit of `kind`. nullopt (with an error) otherwise.
  std::optional<std::string> path(const SNode& t, const char* key, const char* what,
                                  InputKind kind);
  // True (with an error at the key) when the path a kPath key names exists but is not a regular
  // file after following symlinks (a directory, a FIFO, a device): checked before the file's
  // format, whose extension such a path rarely has. False otherwise, with nothing reported.
  bool not_a_file(const SNode& t, const char* key, const char* what);
  // For an .obj file named by `key`: its faces, material libraries and textures
  // (runtime/obj_check.h), each problem reported at its line in the OBJ or MTL file with a note
  // at the key. False on a problem.
  bool obj_file(const SNode& key, const std::string& file);
  // The real path of the manifest's folder: what inputs must stay inside.
  std::filesystem::path root() const;
};

// Height keys: a number (metres after units) or a rule.
HeightRule height_rule(const SNode& v, double length_factor, double& value);

}  // namespace r3dm
