#include "runtime/ops/flatten.h"

#include <ostream>

#include "runtime/exec/executor_state.h"
#include "runtime/json.h"
#include "runtime/kernels/boundary_insert.h"
#include "runtime/ops/height_edit.h"
#include "runtime/ops/op_util.h"

namespace r3dm::ops {

void write_json(JsonWriter& j, const PlanEdit& e, const FlattenOp& op, bool) {
  j.key("polygons");
  write_polygons(j, e.polygons);
  j.key("blend").value(op.blend, 4);
  j.key("propagate").value(word(op.propagate));
  j.key("mode").value(word(op.mode));
  j.key("height_rule").value(word(op.rule));
  j.key("target").begin_object().key("a").value(op.a, 9).key("b").value(op.b, 9);
  j.key("c").value(op.c, 4).end_object();
  j.key("height_samples").value(op.height_samples);
  if (op.seats_model) j.key("seats_model").value(true);
}

void write_text(std::ostream& o, const PlanEdit& e, const FlattenOp& op, const DatasetInfo&) {
  if (op.rule == HeightRule::kPlane) {
    // Shown at the footprint's centre with its slopes: what a reviewer can check.
    const double cx = 0.5 * (e.bbox[0] + e.bbox[2]), cy = 0.5 * (e.bbox[1] + e.bbox[3]);
    o << "  target    plane through " << f2(op.a * cx + op.b * cy + op.c) << " m at (" << f2(cx)
      << ", " << f2(cy) << "), rising " << f2(100 * op.a) << " % east and " << f2(100 * op.b)
      << " % north (from " << op.height_samples << " boundary samples)\n";
  } else if (op.rule == HeightRule::kValue) {
    o << "  target    " << f2(op.c) << " m\n";
  } else {
    o << "  target    " << f2(op.c) << " m from \"" << word(op.rule) << "\" of "
      << op.height_samples << " finest-level samples\n";
  }
  o << "  mode      " << word(op.mode) << ", blend " << f2(op.blend) << " m, propagate "
    << word(op.propagate) << "\n";
}

std::string input_file(const FlattenOp&) { return ""; }
// The boundary's outer edge (the blend band's, or the wall's when blend = 0), arcs included.
double reach(const FlattenOp& op) { return boundary_reach(op.blend); }
std::optional<double> target_height(const FlattenOp& op, double x, double y) {
  return op.a * x + op.b * y + op.c;
}
std::optional<std::array<double, 2>> stands_at(const FlattenOp&) { return std::nullopt; }
bool reads_finest(const FlattenOp& op) { return op.propagate != Propagation::kDirect; }
bool leaves_checked_together(const FlattenOp&) { return false; }

Status prepare(exec::Executor& x, size_t i, const FlattenOp& op) {
  HeightOp h;
  h.kind = HeightOp::Kind::kFlatten;
  h.a = op.a, h.b = op.b, h.c = op.c;
  h.mode = op.mode == FlattenMode::kCut    ? HeightOp::Mode::kCut
           : op.mode == FlattenMode::kFill ? HeightOp::Mode::kFill
                                           : HeightOp::Mode::kBoth;
  HeightEdit he = make_height_edit(x.plan.edits[i], x.plan.info, std::move(h), op.blend);
  he.seats_model = op.seats_model;
  x.heights.emplace(i, std::move(he));
  return {};
}

void edit_leaf(exec::Executor& x, const TileKey& k, size_t i, const FlattenOp&, exec::TileWork& w) {
  edit_height_leaf(x, k, i, w);
}

void edit_coarse(exec::Executor& x, const TileKey& k, size_t i, const FlattenOp& op,
                 exec::TileWork& w) {
  edit_height_coarse(x, k, i, op.propagate, w);
}

}  // namespace r3dm::ops
