#pragma once
// The effect of a manifest change on a dataset: two plans of the same dataset compared edit by
// edit (`r3dm-edit diff --dataset`). Resolved parameters come from each edit's plan JSON
// (plan_edit_text), so every edit kind is compared the same way; tiles and files per level from
// the plan's common header fields.
#include <map>
#include <string>
#include <vector>

#include "runtime/plan.h"

namespace r3dm {

struct ParamChange {
  std::string key;  // dotted path in the edit's plan JSON ("target.c", "dz", "clear.blend")
  std::string old_value, new_value;  // "" = absent
};

struct LevelEffect {
  int level = 0;
  size_t tiles_old = 0, tiles_new = 0, tiles_added = 0, tiles_removed = 0;
  size_t files_old = 0, files_new = 0, files_added = 0, files_removed = 0;
};

// Measured on the finest level (runtime/exec/preview.h): the new surface minus the old one.
struct GroundEffect {
  bool measured = false;
  double area_changed = 0;   // m² where |dz| > 1 mm
  double cut = 0, fill = 0;  // m³ removed and added
  double max_abs_dz = 0;     // m
  size_t tiles = 0;          // finest tiles compared
  std::string error;         // why it could not be measured
};

struct EditEffect {
  std::string id;
  bool in_old = false, in_new = false;
  std::vector<ParamChange> parameters;  // only those that differ; all for added/removed
  std::vector<LevelEffect> levels;      // root level first
  size_t files_old = 0, files_new = 0;  // distinct files the edit rewrites
  GroundEffect ground;
};

// The plan edits of manifest edit `id`: itself and its generated companions ("id:clear").
std::vector<const PlanEdit*> plan_edits_of(const Plan& p, const std::string& id);

// Compares what `old_plan` and `new_plan` (either may be null: the edit is added or removed)
// resolve for manifest edit `id`. Ground effects are left unmeasured.
EditEffect compare_plans(const Plan* old_plan, const Plan* new_plan, const std::string& id);

}  // namespace r3dm
