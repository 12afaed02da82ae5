// Before any tile is read: every edit made ready by its kind (runtime/ops/): height operators
// and boundaries, models placed and simplified per level, patches split back into tiles.
#include "runtime/exec/prepare.h"

#include "runtime/exec/executor_state.h"
#include "runtime/plan.h"

namespace r3dm::exec {

Status prepare_edits(Executor& x) {
  for (size_t i = 0; i < x.plan.edits.size(); ++i) {
    const Status s =
        std::visit([&](const auto& op) { return ops::prepare(x, i, op); }, x.plan.edits[i].op);
    if (!s.ok()) return s;
  }
  return {};
}

}  // namespace r3dm::exec
