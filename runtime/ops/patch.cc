#include "runtime/ops/patch.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <ostream>

#include "runtime/bounds.h"
#include "runtime/exec/executor_state.h"
#include "runtime/exec/patch_input.h"
#include "runtime/json.h"
#include "runtime/ops/height_edit.h"
#include "runtime/ops/op_util.h"

namespace r3dm::ops {

void write_json(JsonWriter& j, const PlanEdit& e, const PatchOp& op, bool for_hash) {
  j.key("polygons");
  write_polygons(j, e.polygons);
  j.key("blend").value(0.0, 4);
  j.key("propagate").value(word(op.propagate));
  j.key("patch_file").value(file_field(op.file, for_hash));
  j.key("origin").begin_array();
  for (double v : op.origin) j.value(v, 4);
  j.end_array();
}

void write_text(std::ostream& o, const PlanEdit&, const PatchOp& op, const DatasetInfo&) {
  o << "  patch     " << std::filesystem::path(op.file).filename().string() << ", origin "
    << f2(op.origin[0]) << " " << f2(op.origin[1]) << " " << f2(op.origin[2]) << ", propagate "
    << word(op.propagate) << "\n";
}

std::string input_file(const PatchOp& op) { return op.file; }
double reach(const PatchOp&) { return 0; }
std::optional<double> target_height(const PatchOp&, double, double) { return std::nullopt; }
std::optional<std::array<double, 2>> stands_at(const PatchOp&) { return std::nullopt; }
bool reads_finest(const PatchOp&) { return true; }
bool leaves_checked_together(const PatchOp&) { return true; }

namespace {

// The patch's new geometry, each triangle in the patched tile under its centroid, else in its
// group's tile where it reaches a neighbour the sculpt does not hold (a building across the
// extract's edge). A triangle farther than a tile from its group's square is an input error:
// kept there it would stand far from the tile that draws it (paged in only near that tile).
Result<std::vector<ModelPiece>> new_pieces(exec::Executor& x, size_t i) {
  std::vector<ModelPiece> fresh;
  const TileGrid& grid = x.plan.info.grid;
  const double reach = grid.tile_size(grid.leaf_level);
  for (auto& [k, w] : x.patches[i]) {
    const std::array<double, 4> sq = x.tile_box(k, 0);
    for (ModelPiece& p : exec::split_new_geometry(w, sq)) {
      for (size_t t = 0; t + 2 < p.tri.size(); t += 3) {
        double cx = 0, cy = 0;
        for (size_t c = 0; c < 3; ++c)
          cx += p.xyz[3 * p.tri[t + c]] / 3, cy += p.xyz[3 * p.tri[t + c] + 1] / 3;
        const TileKey under = grid.key_at(grid.leaf_level, cx, cy);
        if (x.patches[i].count(under)) {
          p.owner.push_back(under);
          continue;
        }
        const double dx = std::max({sq[0] - cx, 0.0, cx - sq[2]});
        const double dy = std::max({sq[1] - cy, 0.0, cy - sq[3]});
        if (!(std::hypot(dx, dy) <= reach)) {
          char at[96];
          std::snprintf(at, sizeof at, "(%.2f, %.2f)", cx, cy);
          return Status::input_error(
              x.plan.edits[i].source + ": new geometry in the group of " + k.name() +
              " (a triangle at " + at + ") stands over " + under.name() +
              ", more than a tile away, which the sculpt does not hold: extract that tile too, "
              "or move the geometry onto the extracted tiles");
        }
        p.owner.push_back(k);
      }
      fresh.push_back(std::move(p));
    }
  }
  return fresh;
}

}  // namespace

// The sculpt split back into tiles; new geometry goes the model path, placed at the finest level
// and simplified per coarser level while it is larger than about a texel there. The patched
// squares are the region coarser levels follow the finest change in.
Status prepare(exec::Executor& x, size_t i, const PatchOp& op) {
  const Plan& plan = x.plan;
  // Only the operator's footprint test is used (edit_coarse): the patched squares, no band.
  HeightEdit region;
  for (const PlanPolygon& p : plan.edits[i].polygons) {
    region.op.outers.push_back(p.outer);
    region.op.holes.push_back(p.holes);
  }
  // Each coarse level follows the sculpt inside the squares as closely as its error bound asks
  // (runtime/exec/coarse_tile.cc: probe points where the level misses the finest change).
  region.outlines = level_outlines(plan.edits[i], plan.info);
  x.heights.emplace(i, std::move(region));
  if (Status s = exec::load_patch(plan, i, op, x.patches[i]); !s.ok()) return s;
  auto pieces = new_pieces(x, i);
  if (!pieces.ok()) return pieces.status();
  std::vector<ModelPiece> fresh = std::move(*pieces);
  if (fresh.empty()) return {};
  Bounds3 b;
  for (const ModelPiece& p : fresh)
    for (size_t v = 0; v < p.xyz.size(); v += 3) b.add(p.xyz[v], p.xyz[v + 1], p.xyz[v + 2]);
  const double size = b.max_extent();
  auto& levels = x.models[i];
  const int leaf = plan.info.grid.leaf_level;
  levels[leaf] = std::move(fresh);
  for (int L = leaf - 1; L >= plan.info.root_level && size >= plan.info.resolution(L); --L)
    levels[L] = simplify_pieces(levels[L + 1], 0.5, plan.info.resolution(L));
  return {};
}

// Repaired by construction: the tile's pieces were merged into one mesh; the transform, its name
// and matrix, and the texture stay the dataset's own. A sculpt that changed nothing keeps the
// tile.
void edit_leaf(exec::Executor& x, const TileKey& k, size_t i, const PatchOp& op,
               exec::TileWork& w) {
  WorldMesh before = w.mesh;
  const WorldMesh& sculpt = x.patches.at(i).at(k);
  if (exec::triangle_set(sculpt, op.origin) != exec::triangle_set(w.mesh, op.origin)) {
    w.mesh = sculpt;
    const TileGrid& g = x.plan.info.grid;
    const double s = g.tile_size(k.level);
    for (size_t v = 0; v < w.mesh.size(); ++v) {
      w.mesh.u[v] = float((w.mesh.x[v] - g.min_x(k)) / s);
      w.mesh.v[v] = float((w.mesh.y[v] - g.min_y(k)) / s);
    }
    w.replaced = true;
    x.patched.insert(k);
  }
  x.deltas.at(i)->add_tile(k.x, k.y, before, w.mesh);
}

// Inside the patched squares, coarser levels follow the finest level's change.
void edit_coarse(exec::Executor& x, const TileKey& k, size_t i, const PatchOp& op,
                 exec::TileWork& w) {
  const HeightOp& region = x.heights.at(i).op;
  const DeltaField& d = *x.deltas.at(i);
  exec::edit_tile(w, {}, region, x.tile_box(k, 1e-9), [&](double px, double py, double z) {
    return z + d.sample(op.propagate, px, py);
  });
}

}  // namespace r3dm::ops
