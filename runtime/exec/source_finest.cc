#include "runtime/exec/source_finest.h"

#include "runtime/exec/executor_state.h"
#include "runtime/kernels/tin_locator.h"
#include "runtime/tile_io.h"

namespace r3dm::exec {

struct SourceFinest::Tile {
  explicit Tile(const WorldMesh& m) : mesh(m), surface(mesh) {}
  WorldMesh mesh;
  MeshSurface surface;
};

SourceFinest::SourceFinest(const Executor& x) : x_(x) {
  for (const PlanFile& f : x.plan.files)
    for (const PlanTile& t : f.tiles)
      if (t.key.level == x.plan.info.grid.leaf_level) planned_.insert(t.key);
}
SourceFinest::~SourceFinest() = default;

const SourceFinest::Tile* SourceFinest::tile(const TileKey& k) {
  std::lock_guard<std::mutex> lock(mu_);
  if (auto it = tiles_.find(k); it != tiles_.end()) return it->second.get();
  if (auto leaf = x_.leaves.find(k); leaf != x_.leaves.end()) {
    return tiles_.emplace(k, std::make_unique<Tile>(load_work(leaf->second.original).mesh))
        .first->second.get();
  }
  // Every finest tile of k's file at once (a file holds a tile's four children), so no file is
  // read twice and none is kept.
  const DatasetInfo& info = x_.plan.info;
  if (auto n = x_.read_source_node(info.file_path(info.file_key(k))); n.ok())
    for (const auto& [name, tr] : find_transforms(n->get())) {
      auto key = TileKey::parse(name);
      if (!key || key->level != info.grid.leaf_level || tiles_.count(*key)) continue;
      if (auto m = read_tile_mesh(*tr); m.ok())
        tiles_.emplace(*key, std::make_unique<Tile>(load_work(*m).mesh));
    }
  return tiles_.emplace(k, nullptr).first->second.get();  // (k itself, or none: no such tile)
}

std::optional<double> SourceFinest::height(double x, double y, const TileKey& within) {
  const TileGrid& g = x_.plan.info.grid;
  const TileKey k = g.key_at(g.leaf_level, x, y);
  TileKey up = k;
  while (up.level > within.level) up = up.parent();
  if (up != within || !planned_.count(k)) return std::nullopt;
  const Tile* t = tile(k);
  return t ? t->surface.height(x, y) : std::nullopt;
}

}  // namespace r3dm::exec
