#include "runtime/ops/offset.h"

#include <ostream>

#include "runtime/exec/executor_state.h"
#include "runtime/json.h"
#include "runtime/kernels/boundary_insert.h"
#include "runtime/ops/height_edit.h"
#include "runtime/ops/op_util.h"

namespace r3dm::ops {

void write_json(JsonWriter& j, const PlanEdit& e, const OffsetOp& op, bool) {
  j.key("polygons");
  write_polygons(j, e.polygons);
  j.key("blend").value(op.blend, 4);
  j.key("propagate").value(word(op.propagate));
  j.key("dz").value(op.dz, 4);
}

void write_text(std::ostream& o, const PlanEdit&, const OffsetOp& op, const DatasetInfo&) {
  o << "  dz        " << f2(op.dz) << " m, blend " << f2(op.blend) << " m, propagate "
    << word(op.propagate) << "\n";
}

std::string input_file(const OffsetOp&) { return ""; }
// The boundary's outer edge (the blend band's, or the wall's when blend = 0), arcs included.
double reach(const OffsetOp& op) { return boundary_reach(op.blend); }
std::optional<double> target_height(const OffsetOp&, double, double) { return std::nullopt; }
std::optional<std::array<double, 2>> stands_at(const OffsetOp&) { return std::nullopt; }
bool reads_finest(const OffsetOp& op) { return op.propagate != Propagation::kDirect; }
bool leaves_checked_together(const OffsetOp&) { return false; }

Status prepare(exec::Executor& x, size_t i, const OffsetOp& op) {
  HeightOp h;
  h.kind = HeightOp::Kind::kOffset;
  h.dz = op.dz;
  x.heights.emplace(i, make_height_edit(x.plan.edits[i], x.plan.info, std::move(h), op.blend));
  return {};
}

void edit_leaf(exec::Executor& x, const TileKey& k, size_t i, const OffsetOp&, exec::TileWork& w) {
  edit_height_leaf(x, k, i, w);
}

void edit_coarse(exec::Executor& x, const TileKey& k, size_t i, const OffsetOp& op,
                 exec::TileWork& w) {
  edit_height_coarse(x, k, i, op.propagate, w);
}

}  // namespace r3dm::ops
