#include "runtime/exec/incremental.h"

#include "runtime/exec/executor_state.h"
#include "runtime/exec/hash_cache.h"
#include "runtime/sha256.h"

namespace r3dm::exec {

namespace {

bool reusable(const Executor& x, const PlanFile& f, const FileInputs& in) {
  auto rec = x.previous.files.find(f.path);
  if (rec == x.previous.files.end() || rec->second.inputs.hash != in.hash) return false;
  // (A record from before subtree extents were kept cannot feed its parent's bounding sphere.)
  if (!(rec->second.xy[0] <= rec->second.xy[2] && rec->second.xy[1] <= rec->second.xy[3]))
    return false;
  auto file = x.inside_previous(f.path),
       desc = x.inside_previous(x.plan.info.descriptor_path(f.key));
  auto sha = [&](const std::filesystem::path& p) {
    return x.hash_cache ? x.hash_cache->sha(p) : sha256_file(p);
  };
  return file.ok() && desc.ok() && sha(*file) == rec->second.out &&
         sha(*desc) == rec->second.descriptor_out;
}

bool checked_together(const PlanEdit& e) {
  return std::visit([](const auto& op) { return ops::leaves_checked_together(op); }, e.op);
}

}  // namespace

void decide_reuse(Executor& x, const std::map<std::string, FileInputs>& inputs) {
  x.kept.clear();
  x.needed_leaves.reset();
  if ((!x.previous.present || x.previous_out.empty()) && x.elsewhere.empty()) return;
  if (x.previous.present && !x.previous_out.empty())
    for (const PlanFile& f : x.plan.files)
      if (!x.elsewhere.count(f.path) && reusable(x, f, inputs.at(f.path))) x.kept.insert(f.path);
  const int leaf = x.plan.info.grid.leaf_level;
  std::set<TileKey> need;
  std::set<size_t> finest_edits;
  bool together = false;
  for (const PlanFile& f : x.plan.files) {
    if (x.kept.count(f.path) || x.elsewhere.count(f.path)) continue;
    for (const PlanTile& t : f.tiles) {
      if (t.key.level == leaf) need.insert(t.key);
      for (size_t e : t.edits) {
        if (reads_finest(x.plan.edits[e])) finest_edits.insert(e);
        together = together || checked_together(x.plan.edits[e]);
      }
    }
  }
  // Tiles checked against each other (patch borders): all of them, then.
  if (together)
    for (size_t e = 0; e < x.plan.edits.size(); ++e)
      if (checked_together(x.plan.edits[e])) finest_edits.insert(e);
  for (size_t e : finest_edits)
    for (const TileKey& k : x.plan.edits[e].tiles_per_level.back()) need.insert(k);
  x.needed_leaves = std::move(need);
}

}  // namespace r3dm::exec
