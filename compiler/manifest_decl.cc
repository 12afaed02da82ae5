#include "compiler/manifest_decl.h"

#include <cmath>

#include "runtime/edit_enums.h"

namespace r3dm {

const TableDecl& defaults_decl() {
  static const TableDecl d{"defaults",
                           {
                               {.name = "blend",
                                .type = KeyType::kLength,
                                .doc = "default blend of flatten and offset edits",
                                .min = 0.0,
                                .max = kMaxBand,
                                .def = 0.0},
                               {.name = "mode",
                                .type = KeyType::kChoice,
                                .doc = "default mode of flatten edits",
                                .choices = words<FlattenMode>(),
                                .def = word(FlattenMode::kBoth)},
                               {.name = "propagate",
                                .type = KeyType::kChoice,
                                .doc = "default propagation of flatten and offset edits",
                                .choices = words<Propagation>(),
                                .def = word(Propagation::kDirect)},
                           }};
  return d;
}

const TableDecl& manifest_decl() {
  static const TableDecl d{
      "manifest",
      {
          {.name = "schema_version",
           .type = KeyType::kInteger,
           .required = true,
           .doc = "manifest format version; this release reads 1",
           .min = 1.0,
           .max = 1.0},
          {.name = "name", .type = KeyType::kString, .doc = "short name of the change"},
          {.name = "description", .type = KeyType::kString, .doc = "what the change is for"},
          {.name = "dataset",
           .type = KeyType::kString,
           .doc = "dataset folder, relative to the manifest (the CLI's --dataset wins)"},
          {.name = "crs",
           .type = KeyType::kString,
           .doc = "CRS of the coordinates, e.g. EPSG:3006+5613 (horizontal + vertical)"},
          {.name = "units",
           .type = KeyType::kChoice,
           .doc = "length unit of heights, dz, blend, z_offset: m (default), ft, us-ft",
           .choices = {"m", "ft", "us-ft"},
           .def = "m"},
          {.name = "defaults",
           .type = KeyType::kTable,
           .doc = "values edits inherit when they do not set them",
           .table = &defaults_decl()},
          {.name = "edit",
           .type = KeyType::kEdits,
           .doc = "the edits, applied in order (see 'order')"},
      }};
  return d;
}

}  // namespace r3dm
