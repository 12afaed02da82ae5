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
  auto it = tiles_.find(k);
  if (it != tiles_.end()) return it->second.get();
  std::unique_ptr<Tile> t;
  if (auto leaf = x_.leaves.find(k); leaf != x_.leaves.end()) {
    t = std::make_unique<Tile>(load_work(leaf->second.original).mesh);
  } else {
    const DatasetInfo& info = x_.plan.info;
    std::error_code ec;
    const std::string rel = info.file_path(info.file_key(k));
    auto f = files_.find(rel);
    if (f == files_.end()) {
      osg::ref_ptr<osg::Node> node;
      if (std::filesystem::exists(x_.src / rel, ec))
        if (auto n = x_.read_source_node(rel); n.ok()) node = *n;
      f = files_.emplace(rel, node).first;
    }
    if (f->second) {
      auto ts = find_transforms(f->second.get());
      if (auto tr = ts.find(k.name()); tr != ts.end())
        if (auto m = read_tile_mesh(*tr->second); m.ok())
          t = std::make_unique<Tile>(load_work(*m).mesh);
    }
  }
  return tiles_.emplace(k, std::move(t)).first->second.get();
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
