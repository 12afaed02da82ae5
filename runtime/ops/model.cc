#include "runtime/ops/model.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <ostream>

#include "runtime/exec/executor_state.h"
#include "runtime/input_file.h"
#include "runtime/json.h"
#include "runtime/ops/op_util.h"

namespace r3dm::ops {

void write_json(JsonWriter& j, const PlanEdit&, const ModelOp& op, bool for_hash) {
  j.key("model_file").value(file_field(op.file, for_hash));
  if (!op.side_files.empty()) {
    // By name from the model's folder (a checkout elsewhere reads the same), with the bytes'
    // hash where the plan is hashed.
    const std::filesystem::path dir = std::filesystem::path(op.file).parent_path();
    j.key("model_side_files").begin_array();
    for (const std::string& f : op.side_files) {
      std::string name = std::filesystem::path(f).lexically_relative(real_path(dir)).string();
      if (name.empty()) name = std::filesystem::path(f).filename().string();
      j.value(for_hash ? file_field(f, true) + " " + name : name);
    }
    j.end_array();
  }
  j.key("position").begin_array();
  for (double v : op.position) j.value(v, 4);
  j.end_array();
  j.key("grid_heading").value(op.grid_heading, 6);
  j.key("z_from_terrain").value(op.z_from_terrain);
  j.key("placement").begin_array();
  for (double v : op.placement) j.value(v, 9);
  j.end_array();
  j.key("min_level").value(op.min_level);
  j.key("simplify_ratio").value(op.simplify_ratio, 4);
  j.key("simplify_error").value(op.simplify_error, 4);
}

void write_text(std::ostream& o, const PlanEdit&, const ModelOp& op, const DatasetInfo& info) {
  o << "  model     " << std::filesystem::path(op.file).filename().string() << " at "
    << f2(op.position[0]) << " " << f2(op.position[1]) << " " << f2(op.position[2])
    << (op.z_from_terrain ? " (z from terrain)" : "") << ", grid heading " << f2(op.grid_heading)
    << ", levels " << op.min_level << ".." << info.grid.leaf_level << "\n";
}

std::string input_file(const ModelOp& op) { return op.file; }
double reach(const ModelOp&) { return 0; }
std::optional<double> target_height(const ModelOp&, double, double) { return std::nullopt; }
std::optional<std::array<double, 2>> stands_at(const ModelOp& op) {
  return std::array<double, 2>{op.position[0], op.position[1]};
}
bool reads_finest(const ModelOp&) { return false; }
bool leaves_checked_together(const ModelOp&) { return false; }

// A triangle whose centroid lies over a tile the dataset lacks (a model at the dataset's edge,
// or over a gap in its coverage) goes to the nearest tile of the level the model has, instead
// of to no tile: the model stays whole at every level (only that level's tiles, as a viewer
// pages them, draw it).
static void adopt_orphans(const DatasetInfo& info, const PlanEdit& e, int level,
                          std::vector<ModelPiece>& pieces) {
  const size_t li = size_t(level - info.root_level);
  if (li >= e.tiles_per_level.size() || e.tiles_per_level[li].empty()) return;
  std::vector<TileKey> have = e.tiles_per_level[li];
  std::sort(have.begin(), have.end());  // (the plan lists them row by row)
  const TileGrid& g = info.grid;
  auto gap2 = [&](const TileKey& k, double x, double y) {
    const double dx = std::max({g.min_x(k) - x, 0.0, x - g.max_x(k)});
    const double dy = std::max({g.min_y(k) - y, 0.0, y - g.max_y(k)});
    return dx * dx + dy * dy;
  };
  for (ModelPiece& p : pieces) {
    std::vector<TileKey> owner;
    bool orphan = false;
    for (size_t t = 0; t + 2 < p.tri.size(); t += 3) {
      double cx = 0, cy = 0;
      for (size_t k = 0; k < 3; ++k)
        cx += p.xyz[3 * p.tri[t + k]], cy += p.xyz[3 * p.tri[t + k] + 1];
      cx /= 3, cy /= 3;
      TileKey at = g.key_at(level, cx, cy);
      if (!std::binary_search(have.begin(), have.end(), at)) {
        orphan = true;
        at = *std::min_element(have.begin(), have.end(), [&](const TileKey& a, const TileKey& b) {
          return gap2(a, cx, cy) < gap2(b, cx, cy);  // (the first of equals: key order)
        });
      }
      owner.push_back(at);
    }
    if (orphan && p.owner.empty()) p.owner = std::move(owner);
  }
}

// Placed once, then one simplified copy per coarser level down to min_level.
Status prepare(exec::Executor& x, size_t i, const ModelOp& op) {
  const DatasetInfo& info = x.plan.info;
  auto pieces = load_model_pieces(op.file, op.placement);
  if (!pieces.ok())
    return Status::input_error("model '" + x.plan.edits[i].id + "': " + pieces.status().message());
  auto& levels = x.models[i];
  levels[info.grid.leaf_level] = std::move(*pieces);
  for (int L = info.grid.leaf_level - 1; L >= op.min_level; --L) {
    const double err = op.simplify_error > 0
                           ? op.simplify_error * std::ldexp(1.0, info.grid.leaf_level - L)
                           : info.resolution(L);
    // Each copy is made from the finer one, so the errors add up: half the level's error per
    // step keeps the sum (err / 2 + err / 4 + ... as the errors double per level) within it.
    levels[L] = simplify_pieces(levels[L + 1], op.simplify_ratio, 0.5 * err);
  }
  for (auto& [L, at_level] : levels) adopt_orphans(info, x.plan.edits[i], L, at_level);
  return {};
}

// The terrain is left as it is (a clear_footprint is its own flatten); the model's pieces are
// inserted by the file job.
void edit_leaf(exec::Executor&, const TileKey&, size_t, const ModelOp&, exec::TileWork&) {}
void edit_coarse(exec::Executor&, const TileKey&, size_t, const ModelOp&, exec::TileWork&) {}

}  // namespace r3dm::ops
