#pragma once
// Does each edit touch the dataset? Footprints and model positions transformed into the
// dataset CRS and compared with its extent (validate --dataset; plan does the full resolve).
#include "compiler/diagnostics.h"
#include "compiler/manifest.h"
#include "runtime/dataset.h"

namespace r3dm {

// Errors for enabled edits wholly outside the dataset's extent, warnings for partly outside.
void check_coverage(const Manifest& m, const DatasetInfo& dataset, Diagnostics& diags);

}  // namespace r3dm
