#include "runtime/exec/shards.h"

#include <algorithm>
#include <vector>

namespace r3dm::exec {

std::map<std::string, int> assign_shards(const Plan& plan, int count) {
  std::map<TileKey, std::vector<const PlanFile*>> subtree;  // root tile -> its plan files
  for (const PlanFile& f : plan.files) {
    TileKey r = f.key;
    while (r.level > plan.info.root_level) r = r.parent();
    subtree[r].push_back(&f);
  }
  std::vector<std::pair<TileKey, size_t>> order;
  for (const auto& [k, fs] : subtree) order.push_back({k, fs.size()});
  std::stable_sort(order.begin(), order.end(),
                   [](const auto& a, const auto& b) { return a.second > b.second; });
  std::vector<size_t> load(size_t(std::max(1, count)), 0);
  std::map<std::string, int> out;
  for (const auto& [k, n] : order) {
    const size_t s = size_t(std::min_element(load.begin(), load.end()) - load.begin());
    load[s] += n;
    for (const PlanFile* f : subtree[k]) out[f->path] = int(s);
  }
  return out;
}

}  // namespace r3dm::exec
