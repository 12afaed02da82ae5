#pragma once
// Incremental builds: which output files a build can take from the previous build at OUT, and
// which finest tiles it must still compute for the others.
#include <map>
#include <string>

#include "runtime/exec/input_hash.h"

namespace r3dm::exec {

struct Executor;

// Fills x.kept and x.needed_leaves. A file is kept when the previous build recorded the same
// inputs hash for it and OUT still holds exactly the bytes it wrote (file and descriptor). The
// finest tiles still computed: those of every rebuilt finest-level file, and every finest tile
// of a propagated or patch edit that touches a rebuilt file (its change field needs them all).
void decide_reuse(Executor& x, const std::map<std::string, FileInputs>& inputs);

}  // namespace r3dm::exec
