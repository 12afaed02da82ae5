// Phase 1 of a build: the finest level, where every edit is applied exactly.
#include <cmath>

#include "runtime/exec/executor_state.h"
#include "runtime/parallel.h"
#include "runtime/plan.h"

namespace r3dm::exec {

// Every edit of the tile in application order, each by its kind (runtime/ops/). The boundaries
// of each run of edits between patches (which replace the mesh) go in first, in one pass.
void Executor::edit_leaf(const TileKey& k, const std::vector<size_t>& edits, TileWork& w) {
  auto is_patch = [&](size_t e) { return std::holds_alternative<PatchOp>(plan.edits[e].op); };
  for (size_t i = 0; i < edits.size(); ++i) {
    if (i == 0 || is_patch(edits[i - 1])) {
      std::vector<const Segments*> run;
      std::vector<const HeightOp*> run_ops;
      for (size_t j = i; j < edits.size() && !is_patch(edits[j]); ++j)
        if (auto h = heights.find(edits[j]); h != heights.end()) {
          // (An edit whose coarse levels read its finest change, propagate != direct, hides
          // nothing: that change is measured against the surface before it, which the earlier
          // boundaries shape.)
          const bool reads = reads_finest(plan.edits[edits[j]]);
          run.push_back(&h->second.finest), run_ops.push_back(reads ? nullptr : &h->second.op);
        }
      insert_ahead(w, run, tile_box(k, 1e-9), run_ops);
    }
    std::visit([&](const auto& op) { ops::edit_leaf(*this, k, edits[i], op, w); },
               plan.edits[edits[i]].op);
  }
}

Status Executor::leaves_phase() {
  std::map<TileKey, std::vector<size_t>> leaf_edits;
  std::map<TileKey, std::string> leaf_file;
  for (const PlanFile& f : plan.files)
    for (const PlanTile& t : f.tiles)
      if (t.key.level == plan.info.grid.leaf_level &&
          (!needed_leaves || needed_leaves->count(t.key)))
        leaf_edits[t.key] = t.edits, leaf_file[t.key] = f.path;
  std::map<std::string, osg::ref_ptr<osg::Node>> files;
  for (const auto& [k, path] : leaf_file)
    if (!files.count(path)) {
      auto n = read_source_node(path);
      if (!n.ok()) return n.status();
      files[path] = *n;
    }
  for (size_t i = 0; i < plan.edits.size(); ++i)
    if (reads_finest(plan.edits[i])) deltas[i] = std::make_unique<DeltaField>();
  std::vector<std::pair<TileKey, TileWork>> work;  // in key order
  for (const auto& [k, edits] : leaf_edits) {
    auto ts = find_transforms(files[leaf_file[k]].get());
    auto it = ts.find(k.name());
    if (it == ts.end())
      return Status::error(leaf_file[k] + ": transform " + k.name() +
                           " not found (the plan does not match the dataset)");
    auto mesh = read_tile_mesh(*it->second);
    if (!mesh.ok()) return Status::input_error(leaf_file[k] + ": " + mesh.status().message());
    if (Status s = check_anchor(plan.info.grid, k, mesh->anchor, leaf_file[k]); !s.ok()) return s;
    work.emplace_back(k, load_work(*mesh));
  }
  // Each tile on its own, on opt.jobs threads, unless an edit gathers the finest level's change
  // (a propagated edit or a patch: its field takes the tiles in key order, so those go one by
  // one). The same result whatever the thread count.
  const bool shared = !deltas.empty() || !patches.empty();
  parallel_for(work.size(), shared ? 1 : opt.jobs, [&](size_t i) {
    edit_leaf(work[i].first, leaf_edits.at(work[i].first), work[i].second);
  });
  for (const auto& [k, w] : work)
    if (w.boundary_failures)
      return Status::error(leaf_file[k] + ": " + k.name() + ": " +
                           std::to_string(w.boundary_failures) +
                           " piece(s) of the edits' boundaries could not be inserted into the "
                           "tile's TIN, so it would not follow the edits there; nothing was "
                           "published (a defect of r3dm-edit: please report it with the manifest)");
  for (auto& [k, w] : work) leaves.emplace(k, std::move(w));
  thin_leaves();
  const TileGrid& g = plan.info.grid;
  for (auto& [e, d] : deltas) d->finish(g.tile_size(g.leaf_level), g.origin_x, g.origin_y);
  source_finest = std::make_unique<SourceFinest>(*this);
  if (Status s = check_patched_borders(); !s.ok()) return s;
  return check_patched_tins();
}

// Every leaf thinned (thin_flat), on opt.jobs threads: each tile on its own, so the result is the
// same whatever the thread count.
void Executor::thin_leaves() {
  std::vector<std::pair<const TileKey*, TileWork*>> all;
  for (auto& [k, w] : leaves) all.push_back({&k, &w});
  parallel_for(all.size(), opt.jobs, [&](size_t i) {
    const TileKey& k = *all[i].first;
    thin_flat(*all[i].second, tile_box(k, 1e-9), thin_budget(k.level), true);
  });
}

// Tile borders: a patch may move border vertices only where the neighbour across is patched the
// same way; otherwise the neighbours would crack apart.
Status Executor::check_patched_borders() const {
  auto side = [](const std::vector<std::array<int64_t, 3>>& pts, int which,
                 const std::array<double, 4>& box) {
    std::vector<std::array<int64_t, 3>> s;
    const int64_t edge = std::llround((which == 0   ? box[0]
                                       : which == 1 ? box[2]
                                       : which == 2 ? box[1]
                                                    : box[3]) *
                                      1e4);
    for (const auto& p : pts)
      if ((which < 2 ? p[0] : p[1]) == edge) s.push_back(p);
    return s;
  };
  for (const TileKey& k : patched) {
    const TileWork& w = leaves.at(k);
    const auto sq = tile_box(k, 0);
    const auto now = border_set(w.mesh, sq), was = border_set(load_work(w.original).mesh, sq);
    const TileKey nb[4] = {{k.level, k.x - 1, k.y},
                           {k.level, k.x + 1, k.y},
                           {k.level, k.x, k.y - 1},
                           {k.level, k.x, k.y + 1}};
    for (int sd = 0; sd < 4; ++sd) {
      if (side(now, sd, sq) == side(was, sd, sq)) continue;
      auto it = leaves.find(nb[sd]);
      const auto nsq = tile_box(nb[sd], 0);
      if (it != leaves.end() && patched.count(nb[sd]) &&
          side(border_set(it->second.mesh, nsq), sd ^ 1, nsq) == side(now, sd, sq))
        continue;
      return Status::input_error("patch moves border vertices of " + k.name() + " towards " +
                                 nb[sd].name() +
                                 " without the same change there; keep tile borders fixed in the "
                                 "modelling tool, or extract and sculpt the neighbour too");
    }
  }
  return {};
}

}  // namespace r3dm::exec
