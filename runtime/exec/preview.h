#pragma once
// The finest level of a plan, in memory: what `r3dm-edit diff --dataset` measures and pictures.
// Only the given finest tiles are computed, by the executor's own leaf phase (so the preview is
// exactly what a build makes there); nothing is written, no output folder is opened, and the
// source is read-locked while it is read, as for a build.
#include <map>
#include <set>

#include "runtime/kernels/boundary_insert.h"
#include "runtime/plan.h"
#include "runtime/plan_diff.h"
#include "runtime/result.h"

namespace r3dm::exec {

// The finest level after a plan: terrain per tile, and the inserted models' triangles.
struct Surfaces {
  std::map<TileKey, WorldMesh> tiles;
  std::vector<double> model_xyz;  // 3 per vertex, dataset coordinates
  std::vector<uint32_t> model_tri;
};

// The surface of each of `leaves` (finest-level tiles) after `plan` is applied: edited where
// the plan edits them, else as in the source; tiles that do not exist are left out. With the
// finest-level pieces of every model the plan inserts.
Result<Surfaces> preview_leaves(const Plan& plan, const std::set<TileKey>& leaves);

// The finest tiles a manifest edit (`id` and its companions such as "id:clear") touches in
// either plan (null: absent).
std::set<TileKey> finest_tiles_of(const Plan* a, const Plan* b, const std::string& id);

// New minus old, cell by cell on a lattice of cell `step` over each tile of `before` (heights
// interpolated in each TIN at the cell centres), at the cells whose centre lies in `box` (xmin
// ymin xmax ymax: an edit's influence box, so that another edit's change in the same tiles is
// not counted as this one's): area where |dz| > 1 mm, cut and fill volumes, the largest |dz|.
GroundEffect measure_ground(const std::map<TileKey, WorldMesh>& before,
                            const std::map<TileKey, WorldMesh>& after, const TileGrid& grid,
                            double step,
                            const std::array<double, 4>& box = {-1e300, -1e300, 1e300, 1e300});

// The lattice cell used for measures and pictures: the dataset's sample spacing.
double sample_step(const DatasetInfo& info);

// Both versions' finest tiles under a set of edits, computed once for every measure and picture.
struct Preview {
  Surfaces before, after;
};

// The effect of each of `ids` (manifest edit ids, added, removed or changed between `old_plan`
// and `new_plan` of one dataset): resolved parameters, tiles and files per level
// (compare_plans), and the ground effect on its finest tiles. `preview`, when given, receives the
// surfaces of every tile measured, and of every finest tile within `margin` metres of an
// edit's influence box (what its pictures show around it).
Result<std::map<std::string, EditEffect>> edit_effects(const Plan& old_plan, const Plan& new_plan,
                                                       const std::vector<std::string>& ids,
                                                       Preview* preview = nullptr,
                                                       double margin = 0);

// The influence box (xmin ymin xmax ymax) of a manifest edit over both plans.
std::array<double, 4> edit_box(const Plan* a, const Plan* b, const std::string& id);

}  // namespace r3dm::exec
