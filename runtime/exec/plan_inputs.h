#pragma once
// A reviewed plan (`plan --out PLAN.json`): the plan with the content hash of every input it was
// made from, and the check `build --plan` makes before applying it. Inputs are the manifest's
// canonical content (so a comment changes nothing), every file the manifest names, the source
// dataset.xml and every source tile and descriptor the build reads, the tool version, and the
// resolved plan's own hash. Equal inputs give the same plan and the same output bytes.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "runtime/plan.h"
#include "runtime/result.h"

namespace r3dm::exec {

struct PlanInputs {
  std::string tool;                           // r3dm-edit version
  std::string manifest, manifest_sha256;      // path as given; canonical content
  std::string dataset;                        // as given
  std::string plan_sha256;                    // Plan::hash: every resolved edit on every tile
  std::map<std::string, std::string> files;   // manifest inputs: path as given -> SHA-256
  std::map<std::string, std::string> source;  // source files read: path in the dataset -> SHA-256
};

// The inputs of `plan`. `manifest_files`: the files the manifest names (path as written ->
// file on disk). `src`: the source dataset's folder.
PlanInputs plan_inputs(const Plan& plan, const std::map<std::string, std::string>& manifest_files,
                       const std::filesystem::path& src);

// The reviewed-plan file: {"format", "version", "inputs": {...}, "plan": plan_json}.
std::string reviewed_plan_json(const PlanInputs& inputs, const Plan& plan);

// Whether `text` (a reviewed-plan file, read back as `reviewed`) is byte for byte the file that
// reviewed_plan_json writes for `now` and `plan` (the inputs and plan of the build about to
// run) with the paths spelled as the file spells them, but for each edit's "source" position
// (a comment or another working folder moves it), the folders of model and patch files (a
// checkout elsewhere; their bytes are in the inputs) and CR line ends: a body edited by hand
// would show a reviewer a plan that is not the one built (the build follows the hashes).
bool body_matches(const std::string& text, const PlanInputs& reviewed, const PlanInputs& now,
                  const Plan& plan);

// Reads the inputs section back. An input error (naming `name`) for a file that is not a
// reviewed plan.
Result<PlanInputs> read_reviewed_plan(const std::string& text, const std::string& name);

// What differs between the reviewed inputs and those of now, one line each ("input file
// apron.geojson changed"); empty when the plan can be applied as reviewed.
std::vector<std::string> changed_inputs(const PlanInputs& reviewed, const PlanInputs& now);

}  // namespace r3dm::exec
