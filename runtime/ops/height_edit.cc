#include "runtime/ops/height_edit.h"

#include "runtime/exec/executor_state.h"
#include "runtime/kernels/target_contour.h"
#include "runtime/ops/op_util.h"

namespace r3dm::ops {

HeightEdit make_height_edit(const PlanEdit& e, const DatasetInfo& info, HeightOp op, double blend) {
  for (const PlanPolygon& p : e.polygons) {
    op.outers.push_back(p.outer);
    op.holes.push_back(p.holes);
  }
  op.blend = blend;
  HeightEdit h{std::move(op),
               boundary_segments(rings_of(e.polygons), blend),
               boundary_segments(rings_of(e.polygons), -1),
               {}};
  h.outlines = level_outlines(e, info);
  return h;
}

std::map<int, LevelOutline> level_outlines(const PlanEdit& e, const DatasetInfo& info) {
  std::map<int, LevelOutline> out;
  for (int L = info.root_level; L < info.grid.leaf_level; ++L) {
    const size_t i = size_t(L - info.root_level);
    if (i < e.tiles_per_level.size() && !e.tiles_per_level[i].empty())
      out[L] = level_outline(rings_of(e.polygons), info.sample_spacing(L));
  }
  return out;
}

void edit_height_leaf(exec::Executor& x, const TileKey& k, size_t i, exec::TileWork& w) {
  const HeightEdit& h = x.heights.at(i);
  auto delta = x.deltas.find(i);
  // A cut or fill flatten: the line where the ground meets the target goes in first
  // (target_contour.h), on the surface as the earlier edits left it.
  if (h.op.kind == HeightOp::Kind::kFlatten && h.op.mode != HeightOp::Mode::kBoth) {
    const exec::Segments contour = target_contour(w.mesh, h.op);
    if (!contour.empty()) exec::insert_edit_boundaries(w, {&contour}, x.tile_box(k, 1e-9));
  }
  WorldMesh before;
  if (delta != x.deltas.end()) before = w.mesh;
  exec::edit_tile(w, h.finest, h.op, x.tile_box(k, 1e-9),
                  [&](double px, double py, double z) { return h.op.apply(px, py, z); });
  if (delta != x.deltas.end()) delta->second->add_tile(k.x, k.y, before, w.mesh);
}

void edit_height_coarse(exec::Executor& x, const TileKey& k, size_t i, Propagation how,
                        exec::TileWork& w) {
  const HeightEdit& h = x.heights.at(i);
  auto delta = x.deltas.find(i);
  const auto box = x.tile_box(k, 1e-9);
  if (how == Propagation::kDirect || delta == x.deltas.end())
    exec::edit_tile(w, h.coarse, h.op, box,
                    [&](double px, double py, double z) { return h.op.apply(px, py, z); });
  else
    exec::edit_tile(w, h.coarse, h.op, box, [&](double px, double py, double z) {
      return z + delta->second->sample(how, px, py);
    });
}

}  // namespace r3dm::ops
