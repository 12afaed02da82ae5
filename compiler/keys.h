#pragma once
// Key declarations: every table of a manifest declares its keys and their types here (one
// place per edit kind, as PDAL stages do). Validation, the XML reader, fmt's key order and the
// generated schemas all come from these declarations, so they cannot drift apart.
#include <limits>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace r3dm {

enum class KeyType {
  kString,  // any string
  kChoice,  // one of `choices`
  kInteger,
  kNumber,  // a plain number (angles, ratios)
  kLength,  // a number in the manifest's length unit (metres unless `units`)
  kBool,
  kHeight,       // a length, or one of `choices` ("min", "max", ...)
  kPosition,     // [x, y, z]; z a number or "terrain"
  kScale,        // a number, or [sx, sy, sz]
  kPoints,       // [[x, y], ...]: one ring
  kRings,        // [[[x, y], ...], ...]: several rings (holes)
  kPath,         // a file, relative to the manifest's folder
  kTable,        // a sub-table declared by `table`
  kBoolOrTable,  // true/false, or a sub-table declared by `table`
  kId,           // a string or an integer (GeoJSON feature ids)
  kEdits,        // the array of edit tables (each declared by its kind)
};

struct TableDecl;

// Bounds of what a map can hold, shared by the key declarations (docs/manifest.md, "Ranges").
constexpr double kMaxHeight = 1e5;  // |height|, |z|, |dz|, |z_offset| in the manifest's unit
constexpr double kMaxBand = 1e4;    // blend, margin, simplification error
constexpr double kMinScale = 1e-4, kMaxScale = 1e4;

// A key's default: what lowering uses when the key is absent, and what the JSON schema prints
// as "default". None for required keys and for defaults that depend on other keys (the doc line
// says how). Lowering does not scale a length default by the manifest's units, so length
// defaults are 0 (a test checks).
struct KeyDefault {
  enum class Type { kNone, kNumber, kWord, kBool } type = Type::kNone;
  double number = 0;
  std::string word;
  bool boolean = false;

  KeyDefault() = default;
  KeyDefault(double v) : type(Type::kNumber), number(v) {}              // NOLINT: implicit
  KeyDefault(const char* w) : type(Type::kWord), word(w) {}             // NOLINT: implicit
  KeyDefault(std::string w) : type(Type::kWord), word(std::move(w)) {}  // NOLINT: implicit
  KeyDefault(bool b) : type(Type::kBool), boolean(b) {}                 // NOLINT: implicit
  bool given() const { return type != Type::kNone; }
};

struct KeyDecl {
  std::string name;
  KeyType type = KeyType::kString;
  bool required = false;
  std::string doc;                   // one line for the reference and the schemas
  std::vector<std::string> choices;  // kChoice, kHeight
  // Valid range of numbers (kInteger, kNumber, kLength, the number of kHeight, the z of
  // kPosition, each factor of kScale); the validator, the schemas and the reference use it.
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  const TableDecl* table = nullptr;  // kTable, kBoolOrTable
  KeyDefault def;
};

struct TableDecl {
  std::string name;           // "manifest", "footprint", "edit (flatten)", ...
  std::vector<KeyDecl> keys;  // in canonical (fmt) order
  const KeyDecl* find(std::string_view key) const;
  // A key the table declares (a programming error otherwise: aborts).
  const KeyDecl& key(std::string_view key) const;
  std::vector<std::string> names() const;
};

}  // namespace r3dm
