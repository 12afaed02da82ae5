#pragma once
// Pieces the kinds' plan JSON and plan text share.
#include <string>
#include <vector>

#include "runtime/plan.h"

namespace r3dm::ops {

// [{"outer": [[x, y], ...], "holes": [...]}, ...], 4 decimals.
void write_polygons(JsonWriter& j, const std::vector<PlanPolygon>& ps);
// An input file as the plan names it: its path, or for hashing "sha256:<hex of its bytes>" (the
// same content under another name or folder is the same edit).
std::string file_field(const std::string& path, bool for_hash);
// A number with two decimals, as plan texts print lengths and heights.
std::string f2(double v);
// Every ring (outer and holes) of polygons.
std::vector<std::vector<std::array<double, 2>>> rings_of(const std::vector<PlanPolygon>& ps);

}  // namespace r3dm::ops
