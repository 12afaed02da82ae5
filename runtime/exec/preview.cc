#include "runtime/exec/preview.h"

#include <cmath>

#include "runtime/exec/executor_state.h"
#include "runtime/exec/prepare.h"
#include "runtime/kernels/tin_locator.h"
#include "runtime/output_dir.h"

namespace r3dm::exec {

namespace fs = std::filesystem;

namespace {

// A finest tile as the source has it (no edit of the plan reaches it).
Result<WorldMesh> source_leaf(const Executor& x, const TileKey& k) {
  const std::string path = x.plan.info.file_path(x.plan.info.file_key(k));
  auto node = x.read_source_node(path);
  if (!node.ok()) return node.status();
  auto ts = find_transforms(node->get());
  auto it = ts.find(k.name());
  if (it == ts.end()) return Status::input_error(path + ": transform " + k.name() + " not found");
  auto mesh = read_tile_mesh(*it->second);
  if (!mesh.ok()) return Status::input_error(path + ": " + mesh.status().message());
  return load_work(*mesh).mesh;
}

}  // namespace

Result<Surfaces> preview_leaves(const Plan& plan, const std::set<TileKey>& leaves) {
  std::error_code ec;
  const fs::path src = fs::canonical(plan.dataset, ec);
  if (ec)
    return Status::input_error(plan.dataset + ": cannot open the source dataset: " + ec.message());
  OutputDirOptions lock_options;
  lock_options.protect = {src};
  auto lock = ReadLock::acquire(src, lock_options);  // no build replaces it while it is read
  if (!lock.ok()) return lock.status();
  const BuildOptions options;  // one thread: the leaf phase is sequential anyway
  Executor x(plan, options, src, fs::path());
  if (Status s = x.check_source_files(); !s.ok()) return s;
  if (Status s = prepare_edits(x); !s.ok()) return s;
  x.needed_leaves = leaves;
  if (Status s = x.leaves_phase(); !s.ok()) return s;
  Surfaces out;
  for (const TileKey& k : leaves) {
    if (auto it = x.leaves.find(k); it != x.leaves.end()) {
      out.tiles[k] = live_mesh(it->second);
      continue;
    }
    if (!fs::exists(src / plan.info.file_path(plan.info.file_key(k)), ec)) continue;
    auto m = source_leaf(x, k);
    if (!m.ok()) return m.status();
    out.tiles[k] = std::move(*m);
  }
  // Models at the finest level they have (the executor prepared every level).
  for (const auto& [e, levels] : x.models) {
    if (levels.empty()) continue;
    for (const ModelPiece& p : levels.rbegin()->second) {
      const uint32_t base = uint32_t(out.model_xyz.size() / 3);
      out.model_xyz.insert(out.model_xyz.end(), p.xyz.begin(), p.xyz.end());
      for (uint32_t i : p.tri) out.model_tri.push_back(base + i);
    }
  }
  return out;
}

std::array<double, 4> edit_box(const Plan* a, const Plan* b, const std::string& id) {
  std::array<double, 4> box{1e300, 1e300, -1e300, -1e300};
  for (const Plan* p : {a, b}) {
    if (!p) continue;
    for (const PlanEdit* e : plan_edits_of(*p, id)) {
      box[0] = std::min(box[0], e->bbox[0]), box[1] = std::min(box[1], e->bbox[1]);
      box[2] = std::max(box[2], e->bbox[2]), box[3] = std::max(box[3], e->bbox[3]);
    }
  }
  return box;
}

std::set<TileKey> finest_tiles_of(const Plan* a, const Plan* b, const std::string& id) {
  std::set<TileKey> out;
  for (const Plan* p : {a, b}) {
    if (!p) continue;
    for (const PlanEdit* e : plan_edits_of(*p, id))
      for (const auto& level : e->tiles_per_level)
        for (const TileKey& k : level)
          if (k.level == p->info.grid.leaf_level) out.insert(k);
  }
  return out;
}

double sample_step(const DatasetInfo& info) {
  return info.grid.tile_size(info.grid.leaf_level) / std::max(1, info.grid_cells);
}

GroundEffect measure_ground(const std::map<TileKey, WorldMesh>& before,
                            const std::map<TileKey, WorldMesh>& after, const TileGrid& grid,
                            double step, const std::array<double, 4>& box) {
  GroundEffect g;
  g.measured = true;
  const double cell = step * step;
  for (const auto& [k, old_mesh] : before) {
    const auto it = after.find(k);
    if (it == after.end()) continue;
    ++g.tiles;
    const MeshSurface a(old_mesh), b(it->second);
    const int n = std::max(1, int(std::lround(grid.tile_size(k.level) / step)));
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double x = grid.min_x(k) + (i + 0.5) * step, y = grid.min_y(k) + (j + 0.5) * step;
        if (!(x >= box[0] && x <= box[2] && y >= box[1] && y <= box[3])) continue;
        const auto za = a.height(x, y), zb = b.height(x, y);
        if (!za || !zb) continue;
        const double dz = *zb - *za;
        if (std::fabs(dz) <= 1e-3) continue;
        g.area_changed += cell;
        (dz < 0 ? g.cut : g.fill) += std::fabs(dz) * cell;
        g.max_abs_dz = std::max(g.max_abs_dz, std::fabs(dz));
      }
  }
  return g;
}

namespace {

// Every finest tile whose square meets `box` grown by `margin`.
void tiles_near(const DatasetInfo& info, std::array<double, 4> box, double margin,
                std::set<TileKey>& out) {
  if (box[0] > box[2]) return;
  const TileGrid& g = info.grid;
  const int L = g.leaf_level;
  const TileKey a = g.key_at(L, box[0] - margin, box[1] - margin);
  const TileKey c = g.key_at(L, box[2] + margin, box[3] + margin);
  if ((c.x - a.x + 1) * (c.y - a.y + 1) > 4096) return;  // a picture that large is refused later
  for (int64_t y = a.y; y <= c.y; ++y)
    for (int64_t x = a.x; x <= c.x; ++x) out.insert({L, x, y});
}

}  // namespace

Result<std::map<std::string, EditEffect>> edit_effects(const Plan& old_plan, const Plan& new_plan,
                                                       const std::vector<std::string>& ids,
                                                       Preview* preview, double margin) {
  std::map<std::string, EditEffect> out;
  std::set<TileKey> all;
  for (const std::string& id : ids) {
    out[id] = compare_plans(&old_plan, &new_plan, id);
    for (const TileKey& k : finest_tiles_of(&old_plan, &new_plan, id)) all.insert(k);
    if (preview) tiles_near(new_plan.info, edit_box(&old_plan, &new_plan, id), margin, all);
  }
  auto before = preview_leaves(old_plan, all);
  if (!before.ok()) return before.status();
  auto after = preview_leaves(new_plan, all);
  if (!after.ok()) return after.status();
  const double step = sample_step(new_plan.info);
  for (const std::string& id : ids) {
    std::map<TileKey, WorldMesh> b, a;
    for (const TileKey& k : finest_tiles_of(&old_plan, &new_plan, id)) {
      if (auto it = before->tiles.find(k); it != before->tiles.end()) b[k] = it->second;
      if (auto it = after->tiles.find(k); it != after->tiles.end()) a[k] = it->second;
    }
    // (Within the edit's own influence box: another changed edit in the same tiles is its own.)
    out[id].ground =
        measure_ground(b, a, new_plan.info.grid, step, edit_box(&old_plan, &new_plan, id));
  }
  if (preview) *preview = {std::move(*before), std::move(*after)};
  return out;
}

}  // namespace r3dm::exec
