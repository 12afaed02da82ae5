// Before any tile is read: every edit made ready by its kind (runtime/ops/): height operators
// and boundaries, models placed and simplified per level, patches split back into tiles.
#include "runtime/exec/prepare.h"

#include "runtime/exec/executor_state.h"
#include "runtime/plan.h"

namespace r3dm::exec {

namespace {

// The edits a tile this build computes applies: all of them, unless the build is incremental
// or a shard (an edit on kept files only has nothing to be made ready for).
std::vector<bool> edits_needed(const Executor& x) {
  std::vector<bool> need(x.plan.edits.size(), !x.needed_leaves.has_value());
  if (!x.needed_leaves) return need;
  const int leaf = x.plan.info.grid.leaf_level;
  for (const PlanFile& f : x.plan.files) {
    const bool built = !x.kept.count(f.path) && !x.elsewhere.count(f.path);
    for (const PlanTile& t : f.tiles)
      if (built || (t.key.level == leaf && x.needed_leaves->count(t.key)))
        for (size_t e : t.edits) need[e] = true;
  }
  return need;
}

}  // namespace

Status prepare_edits(Executor& x) {
  const std::vector<bool> need = edits_needed(x);
  for (size_t i = 0; i < x.plan.edits.size(); ++i) {
    if (!need[i]) continue;
    const Status s =
        std::visit([&](const auto& op) { return ops::prepare(x, i, op); }, x.plan.edits[i].op);
    if (!s.ok()) return s;
  }
  return {};
}

}  // namespace r3dm::exec
