#pragma once
// The manifest model shared by both syntaxes: what validation produces and the resolver reads.
// Lengths are already in metres; coordinates are still in their CRS (resolved later).
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "compiler/diagnostics.h"

namespace r3dm {

using Point2 = std::array<double, 2>;
using Ring = std::vector<Point2>;  // not closed (no repeated last point)

struct Polygon {
  Ring outer;               // counter-clockwise
  std::vector<Ring> holes;  // clockwise
};

struct Footprint {
  Loc loc;
  std::string crs;          // of the coordinates ("" = the manifest's crs)
  std::vector<Polygon> polygons;
  std::string origin;       // "polygon", "wkt", "geojson:<path>" (for messages)
};

enum class HeightRule { kValue, kMin, kMax, kMean, kMedian, kPlane };

struct FlattenEdit {
  Footprint footprint;
  HeightRule rule = HeightRule::kValue;
  double height = 0;        // metres, kValue only
  std::string mode = "both";
  double blend = 0;
  std::string propagate = "direct";
};

struct OffsetEdit {
  Footprint footprint;
  double dz = 0;
  double blend = 0;
  std::string propagate = "direct";
};

struct ClearFootprint {
  HeightRule rule = HeightRule::kMin;
  double height = 0;
  std::string mode = "both";
  double blend = 0;
  double margin = 0;        // metres around the model's footprint
};

struct ModelEdit {
  std::string source;       // absolute path
  std::string source_text;  // as written
  std::array<double, 3> position{0, 0, 0};
  bool z_terrain = false;
  double z_offset = 0;
  double heading = 0, pitch = 0, roll = 0;  // degrees
  std::array<double, 3> scale{1, 1, 1};
  std::string up_axis = "z";
  std::string anchor = "origin";
  std::optional<ClearFootprint> clear;
  int min_level = -1;       // -1: automatic
  double simplify_ratio = 0.5;   // triangle ratio per coarser level
  double simplify_error = 0;     // 0: from each level's resolution
};

struct PatchEdit {
  std::string source;       // absolute path of the sculpted extract
  std::string source_text;
  std::string propagate = "raycast";
  std::array<double, 3> origin{0, 0, 0};
  bool has_origin = false;  // else read from the file
};

struct Edit {
  std::string id;
  std::string kind;
  Loc loc;                  // the edit's table
  bool enabled = true;
  std::string note;
  int64_t order = 0;
  size_t index = 0;         // position in the file
  FlattenEdit flatten;      // kind == "flatten"
  OffsetEdit offset;        // kind == "offset"
  ModelEdit model;          // kind == "model"
  PatchEdit patch;          // kind == "patch"
};

struct Manifest {
  std::string path;
  int64_t schema_version = 0;
  std::string name, description;
  std::string dataset;      // as written, resolved against the manifest folder
  std::string crs;
  std::string units = "m";
  bool allow_outside_paths = false;  // inputs may resolve outside the manifest's folder
  std::vector<Edit> edits;  // in application order (order, then file position)
  // SHA-256 of the canonical TOML form: the same for any spelling, comment or syntax (TOML or
  // XML) of the same content. Set by load_manifest.
  std::string canonical_sha256;
};

}  // namespace r3dm
