#pragma once
// Resolve: a validated manifest + a dataset -> the plan. Coordinates into the dataset CRS with
// PROJ (horizontal and vertical), each edit's influence region, the affected tiles of every
// level by quadtree arithmetic (cost proportional to the affected tiles, never a scan), their
// files and transform nodes confirmed against the descriptors, and the global quantities
// (flatten targets, terrain clamps) computed once from the finest level.
#include <optional>
#include <string>

#include "compiler/diagnostics.h"
#include "compiler/manifest.h"
#include "runtime/plan.h"

namespace r3dm {

// Returns the plan, or nullopt when an error was reported. Warnings (partly outside,
// conflicting overlaps, assumed vertical datums) go to diags as well.
std::optional<Plan> resolve(const Manifest& m, const std::string& dataset_dir, Diagnostics& diags);

// load_manifest, then resolve: the plan of a manifest file, or nullopt when either reported an
// error (in diags).
std::optional<Plan> plan_manifest_file(const std::string& manifest, const std::string& dataset_dir,
                                       Diagnostics& diags);

// The human-readable plan (what `r3dm-edit plan` prints).
std::string plan_text(const Plan& p);

}  // namespace r3dm
