#pragma once
// The build steps flatten and offset share: a height operator (runtime/kernels/height_ops.h)
// evaluated on every vertex it may change, after the edit's boundary is inserted into the TIN.
#include <map>

#include "runtime/exec/tile_work.h"
#include "runtime/kernels/height_ops.h"
#include "runtime/kernels/point_insert.h"

namespace r3dm::ops {

// One height edit made ready for the build: its operator, and the boundaries it inserts. The
// finest level inserts the footprint and the blend band's outer edge exactly (`finest`); coarser
// TINs follow each level's simplified outline (below) only as far as the level's error bound
// needs (runtime/exec/coarse_tile.cc), and `coarse` (the footprint's own edge) only marks what
// they must not insert, which keeps their triangle counts (and draw cost) close to the source's.
struct HeightEdit {
  HeightOp op;
  exec::Segments finest, coarse;
  // What each coarse level the edit reaches follows of its outline (runtime/exec/coarse_tile.cc),
  // made once here rather than in every tile.
  std::map<int, LevelOutline> outlines;
  bool seats_model = false;  // FlattenOp::seats_model
};

// The operator of edit `e` with the kind-specific fields (kind, target or dz, mode) already set
// in `op`: polygons and blend are added here, and the outline of every coarse level of `info`
// that the edit has tiles at.
HeightEdit make_height_edit(const PlanEdit& e, const DatasetInfo& info, HeightOp op, double blend);
// The outline of every coarse level of `info` that edit `e` has tiles at (level_outline).
std::map<int, LevelOutline> level_outlines(const PlanEdit& e, const DatasetInfo& info);
// The finest tile `k`: boundary inserted, operator applied; the change recorded for propagation
// when edit `i` has a delta field.
void edit_height_leaf(exec::Executor& x, const TileKey& k, size_t i, exec::TileWork& w);
// A coarser tile: evaluated directly, or by the finest level's change (`how`) when edit `i`
// propagates.
void edit_height_coarse(exec::Executor& x, const TileKey& k, size_t i, Propagation how,
                        exec::TileWork& w);

}  // namespace r3dm::ops
