#include "runtime/ops/model.h"

#include <cmath>
#include <filesystem>
#include <ostream>

#include "runtime/exec/executor_state.h"
#include "runtime/json.h"
#include "runtime/ops/op_util.h"

namespace r3dm::ops {

void write_json(JsonWriter& j, const PlanEdit&, const ModelOp& op, bool for_hash) {
  j.key("model_file").value(file_field(op.file, for_hash));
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
    levels[L] = simplify_pieces(levels[L + 1], op.simplify_ratio, err);
  }
  return {};
}

// The terrain is left as it is (a clear_footprint is its own flatten); the model's pieces are
// inserted by the file job.
void edit_leaf(exec::Executor&, const TileKey&, size_t, const ModelOp&, exec::TileWork&) {}
void edit_coarse(exec::Executor&, const TileKey&, size_t, const ModelOp&, exec::TileWork&) {}

}  // namespace r3dm::ops
