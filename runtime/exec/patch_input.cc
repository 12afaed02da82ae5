#include "runtime/exec/patch_input.h"

#include <cmath>
#include <optional>
#include <osg/Geode>
#include <osg/Geometry>
#include <osg/NodeVisitor>
#include <osg/Transform>
#include <set>

#include "runtime/model_io.h"
#include "runtime/tile_io.h"

namespace r3dm::exec {

// The sculpted file split back: every Geometry goes to the tile named by itself, its Geode or
// the nearest enclosing node (extra groups, several Geodes, split Geometries are all fine);
// positions get the extract's origin back and are welded per tile.
// Geometry that is not terrain any more (a building modelled on top of the TIN) is a connected
// piece that does not reach the tile's border: it leaves the terrain and becomes a model piece.
std::vector<ModelPiece> split_new_geometry(WorldMesh& w, const std::array<double, 4>& sq) {
  const size_t n = w.size();
  std::vector<uint32_t> parent(n);
  for (size_t i = 0; i < n; ++i) parent[i] = uint32_t(i);
  auto find = [&](uint32_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  for (size_t t = 0; t + 2 < w.tri.size(); t += 3)
    for (int k = 1; k < 3; ++k) parent[find(w.tri[t + size_t(k)])] = find(w.tri[t]);
  const double eps = 1e-6 * (sq[2] - sq[0]);
  std::set<uint32_t> terrain;
  for (size_t v = 0; v < n; ++v) {
    // (On the square's outline: on one of its four lines, within its extent.)
    const bool within = w.x[v] > sq[0] - eps && w.x[v] < sq[2] + eps && w.y[v] > sq[1] - eps &&
                        w.y[v] < sq[3] + eps;
    if (within && (std::fabs(w.x[v] - sq[0]) < eps || std::fabs(w.x[v] - sq[2]) < eps ||
                   std::fabs(w.y[v] - sq[1]) < eps || std::fabs(w.y[v] - sq[3]) < eps))
      terrain.insert(find(uint32_t(v)));
  }
  std::map<uint32_t, ModelPiece> pieces;
  std::vector<uint32_t> keep;
  for (size_t t = 0; t + 2 < w.tri.size(); t += 3) {
    const uint32_t c = find(w.tri[t]);
    if (terrain.count(c) || terrain.empty()) {
      keep.insert(keep.end(), {w.tri[t], w.tri[t + 1], w.tri[t + 2]});
      continue;
    }
    ModelPiece& p = pieces[c];
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = w.tri[t + size_t(k)];
      p.tri.push_back(uint32_t(p.xyz.size() / 3));
      p.xyz.insert(p.xyz.end(), {w.x[v], w.y[v], w.z[v]});
    }
  }
  w.tri.swap(keep);
  std::vector<ModelPiece> out;
  for (auto& [c, p] : pieces) {
    p.state = new osg::StateSet;
    out.push_back(std::move(p));
  }
  return out;
}

Status load_patch(const Plan& plan, size_t index, const PatchOp& op,
                  std::map<TileKey, WorldMesh>& out) {
  const PlanEdit& e = plan.edits[index];
  auto node = read_model(op.file);
  if (!node.ok()) return node.status();
  struct Split : osg::NodeVisitor {
    Split() : osg::NodeVisitor(TRAVERSE_ALL_CHILDREN) {}
    void apply(osg::Geode& g) override {
      for (unsigned i = 0; i < g.getNumDrawables(); ++i)
        if (osg::Geometry* geom = g.getDrawable(i)->asGeometry()) take(*geom, g);
    }
    void take(osg::Geometry& geom, osg::Geode&) {
      const std::optional<TileKey> k = patch_group_tile(geom, getNodePath(), leaf);
      if (!k) return;
      const auto* v = dynamic_cast<const osg::Vec3Array*>(geom.getVertexArray());
      if (!v) return;
      const osg::Matrixd m = osg::computeLocalToWorld(getNodePath());
      WorldMesh& w = (*out)[*k];
      auto& weld = welds[*k];
      std::vector<uint32_t> map(v->size());
      for (size_t i = 0; i < v->size(); ++i) {
        const osg::Vec3d p = osg::Vec3d((*v)[i]) * m;
        const std::array<double, 3> q{p.x() + origin[0], p.y() + origin[1], p.z() + origin[2]};
        auto [it, fresh] = weld.emplace(q, uint32_t(w.size()));
        if (fresh) w.add(q[0], q[1], q[2], 0, 0);
        map[i] = it->second;
      }
      const std::vector<uint32_t> tris = triangle_indices(geom);
      for (size_t t = 0; t + 2 < tris.size(); t += 3) {
        const uint32_t a = map[tris[t]], b = map[tris[t + 1]], c = map[tris[t + 2]];
        if (a != b && b != c && a != c)
          w.tri.insert(w.tri.end(), {a, b, c});  // welding may collapse some
      }
    }
    int leaf = 0;
    std::array<double, 3> origin{};
    std::map<TileKey, WorldMesh>* out = nullptr;
    std::map<TileKey, std::map<std::array<double, 3>, uint32_t>> welds;
  } split;
  split.leaf = plan.info.grid.leaf_level;
  split.origin = op.origin;
  split.out = &out;
  (*node)->accept(split);
  for (const auto& t : e.tiles_per_level.back())
    if (!out.count(t)) return Status::error(op.file + ": no geometry for tile " + t.name());
  // Counter-clockwise seen from above, as the dataset's TINs (some exporters flip faces).
  for (auto& [k, w] : out)
    for (size_t t = 0; t + 2 < w.tri.size(); t += 3) {
      const uint32_t a = w.tri[t], b = w.tri[t + 1], c = w.tri[t + 2];
      if ((w.x[b] - w.x[a]) * (w.y[c] - w.y[a]) - (w.y[b] - w.y[a]) * (w.x[c] - w.x[a]) < 0)
        std::swap(w.tri[t + 1], w.tri[t + 2]);
    }
  return {};
}

}  // namespace r3dm::exec
