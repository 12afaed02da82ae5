#pragma once
// Why a build rebuilt or kept each output file, in the manner of `ninja -d explain`: the build
// writes it as OUT/r3dm-edit.explain.json and `r3dm-edit explain OUT` prints it. This is the only
// file of OUT that differs between an incremental and a clean build of the same inputs.
#include <map>
#include <set>
#include <string>

#include "runtime/exec/build_record.h"
#include "runtime/plan.h"

namespace r3dm::exec {

// For each plan file: "rebuilt" or "kept", the reasons (one sentence each), the edits that touch
// it and its tiles; and the files of the previous build that no edit touches any more.
// `elsewhere`: files another shard builds (left out).
std::string explain_json(const Plan& plan, const std::map<std::string, FileInputs>& inputs,
                         const PreviousBuild& previous, const std::set<std::string>& kept,
                         const std::set<std::string>& elsewhere = {});

// What changed between two edit content texts (plan_edit_text), key by key: "blend 6.0000 ->
// 12.0000", "polygons changed".
std::string edit_change(const std::string& before, const std::string& after);

}  // namespace r3dm::exec
