#pragma once
// The build's first step (prepare.cc): every edit made ready before any tile is read.
#include "runtime/result.h"

namespace r3dm::exec {

struct Executor;

// Calls each edit's ops::prepare in plan order: fills x.heights, x.models (placed and simplified
// per level) and x.patches (split per finest tile). Errors: a model or patch file that cannot be
// read or placed; the first one is returned.
Status prepare_edits(Executor& x);

}  // namespace r3dm::exec
