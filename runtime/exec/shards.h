#pragma once
// Sharded builds for batch schedulers (docs/workflows/scale.md): `build --shard I/N` builds a
// deterministic share of a plan's output files; `merge` joins the shards into one OUT.
//
// Shares are whole root subtrees: a file's output depends on its children's (their bounds), and
// on nothing outside its root subtree but dataset.xml's extent and root.osgb, which merge
// writes. Subtrees go to shards largest first, each to the least loaded (lowest index on ties):
// the assignment depends only on the plan.
#include <map>
#include <string>

#include "runtime/plan.h"

namespace r3dm::exec {

// Shard index (0-based) of every plan file, for `count` shards.
std::map<std::string, int> assign_shards(const Plan& plan, int count);

}  // namespace r3dm::exec
