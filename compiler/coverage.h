#pragma once
// Does each edit touch the dataset? Footprints and model positions transformed into the
// dataset CRS and compared with its extent (validate --dataset; plan does the full resolve).
#include <array>
#include <string>
#include <vector>

#include "compiler/crs.h"
#include "compiler/diagnostics.h"
#include "compiler/manifest.h"
#include "runtime/dataset.h"

namespace r3dm {

// Errors for enabled edits wholly outside the dataset's extent, warnings for partly outside.
// One PROJ transformation per CRS, so the cost is proportional to the edits.
void check_coverage(const Manifest& m, const DatasetInfo& dataset, Diagnostics& diags);

// For points that fall wholly outside `extent` after `t`: "; with x and y swapped ..." when
// swapping each point's first two coordinates would put them all inside, else "".
std::string swapped_axes_hint(const std::vector<std::array<double, 3>>& points,
                              const CrsTransform& t, const Box3& extent);

}  // namespace r3dm
