#pragma once
// The renderings of a ManifestDiff: text (read like `terraform plan`), JSON (the stable schema
// of docs/diff-format.md) and Markdown (a pull-request comment). Same diff, same bytes.
#include <map>
#include <string>

#include "compiler/diff/manifest_diff.h"
#include "runtime/plan_diff.h"

namespace r3dm {

struct ReportOptions {
  // Folder of the pictures as the report links them ("" = no pictures): <id>-before.png,
  // <id>-after.png and <id>-dz.png for every added, changed or reordered edit.
  std::string images;
  // With --dataset: the effect of each added, removed, changed or reordered edit, by id.
  const std::map<std::string, EditEffect>* effects = nullptr;
};

std::string diff_text(const ManifestDiff& d, const ReportOptions& o = {});
std::string diff_json(const ManifestDiff& d, const ReportOptions& o = {});
std::string diff_markdown(const ManifestDiff& d, const ReportOptions& o = {});

// "2 added, 1 changed, 1 removed, 0 reordered, 3 unchanged": the one-line total.
std::string diff_total(const ManifestDiff& d);

// Footprint figures in words: "area 2700.0 -> 2900.0 (+200.0), 4 -> 5 vertices (+1 -0),
// outline moved up to 3.20".
std::string footprint_text(const FootprintChange& f);

// The ground effect in words: "12 tiles: 1234.0 m² changed, cut 12.3 m³, fill 45.6 m³,
// largest |dz| 1.50 m".
std::string ground_text(const GroundEffect& g);

}  // namespace r3dm
