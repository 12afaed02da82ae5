#include "runtime/patch_groups.h"

#include <osg/Geode>
#include <osg/NodeVisitor>

namespace r3dm {

std::optional<TileKey> patch_group_tile(const osg::Geometry& geom, const osg::NodePath& path,
                                        int leaf) {
  std::optional<TileKey> k = TileKey::find_in(geom.getName(), leaf);
  for (auto it = path.rbegin(); !k && it != path.rend(); ++it)  // the Geode, then its parents
    k = TileKey::find_in((*it)->getName(), leaf);
  return k;
}

std::set<TileKey> patch_tiles(osg::Node& patch, int leaf) {
  struct Tiles : osg::NodeVisitor {
    Tiles() : osg::NodeVisitor(TRAVERSE_ALL_CHILDREN) {}
    void apply(osg::Geode& g) override {
      for (unsigned i = 0; i < g.getNumDrawables(); ++i) {
        const osg::Geometry* geom = g.getDrawable(i)->asGeometry();
        if (!geom || !dynamic_cast<const osg::Vec3Array*>(geom->getVertexArray())) continue;
        if (auto k = patch_group_tile(*geom, getNodePath(), leaf)) tiles.insert(*k);
      }
    }
    int leaf = 0;
    std::set<TileKey> tiles;
  } v;
  v.leaf = leaf;
  patch.accept(v);
  return v.tiles;
}

}  // namespace r3dm
