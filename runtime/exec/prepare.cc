// Before any tile is read: each edit's height operator and boundaries, each model placed and
// simplified per level, each patch split back into tiles.
#include "runtime/exec/prepare.h"

#include <algorithm>
#include <cmath>

#include "runtime/exec/executor_state.h"
#include "runtime/exec/patch_input.h"
#include "runtime/model_io.h"

namespace r3dm::exec {

namespace {

void prepare_height_ops(Executor& x) {
  for (const PlanEdit& e : x.plan.edits) {
    x.ops.push_back(make_op(e));
    const bool inserts = e.kind == "flatten" || e.kind == "offset";
    x.finest_segments.push_back(inserts ? boundary_segments(rings_of(e), e.blend) : Segments{});
    x.coarse_segments.push_back(inserts ? boundary_segments(rings_of(e), 0.0) : Segments{});
  }
}

// Models: placed once, then one simplified copy per coarser level down to min_level.
Status prepare_models(Executor& x) {
  const Plan& plan = x.plan;
  for (size_t i = 0; i < plan.edits.size(); ++i) {
    const PlanEdit& e = plan.edits[i];
    if (e.kind != "model") continue;
    x.skip.insert(i);  // not a height operator
    auto pieces = load_model_pieces(e.model_file, e.placement);
    if (!pieces.ok())
      return Status::input_error("model '" + e.id + "': " + pieces.status().message());
    auto& levels = x.models[i];
    levels[plan.info.grid.leaf_level] = std::move(*pieces);
    for (int L = plan.info.grid.leaf_level - 1; L >= e.min_level; --L) {
      const double err = e.simplify_error > 0
                             ? e.simplify_error * std::ldexp(1.0, plan.info.grid.leaf_level - L)
                             : plan.info.resolution(L);
      levels[L] = simplify_pieces(levels[L + 1], e.simplify_ratio, err);
    }
  }
  return {};
}

// A patch's new geometry, with each triangle kept in a patched tile: the one under its
// centroid, else its own.
std::vector<ModelPiece> patch_pieces(Executor& x, size_t i) {
  std::vector<ModelPiece> fresh;
  const TileGrid& grid = x.plan.info.grid;
  for (auto& [k, w] : x.patches[i])
    for (ModelPiece& p : split_new_geometry(w, x.tile_box(k, 0))) {
      for (size_t t = 0; t + 2 < p.tri.size(); t += 3) {
        double cx = 0, cy = 0;
        for (size_t c = 0; c < 3; ++c)
          cx += p.xyz[3 * p.tri[t + c]] / 3, cy += p.xyz[3 * p.tri[t + c] + 1] / 3;
        const TileKey under = grid.key_at(grid.leaf_level, cx, cy);
        p.owner.push_back(x.patches[i].count(under) ? under : k);
      }
      fresh.push_back(std::move(p));
    }
  return fresh;
}

// Patches: new geometry goes the model path, placed at the finest level and simplified per
// coarser level while it is larger than about a texel there.
Status prepare_patches(Executor& x) {
  const Plan& plan = x.plan;
  for (size_t i = 0; i < plan.edits.size(); ++i) {
    if (plan.edits[i].kind != "patch") continue;
    if (Status s = load_patch(plan, i, x.patches[i]); !s.ok()) return s;
    std::vector<ModelPiece> fresh = patch_pieces(x, i);
    if (fresh.empty()) continue;
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    for (const ModelPiece& p : fresh)
      for (size_t v = 0; v < p.xyz.size(); v += 3)
        for (size_t k = 0; k < 3; ++k)
          lo[k] = std::min(lo[k], p.xyz[v + k]), hi[k] = std::max(hi[k], p.xyz[v + k]);
    const double size = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
    auto& levels = x.models[i];
    const int leaf = plan.info.grid.leaf_level;
    levels[leaf] = std::move(fresh);
    for (int L = leaf - 1; L >= plan.info.root_level && size >= plan.info.resolution(L); --L)
      levels[L] = simplify_pieces(levels[L + 1], 0.5, plan.info.resolution(L));
  }
  return {};
}

}  // namespace

Status prepare_edits(Executor& x) {
  prepare_height_ops(x);
  if (Status s = prepare_models(x); !s.ok()) return s;
  return prepare_patches(x);
}

}  // namespace r3dm::exec
