#pragma once
// Which finest tile each part of a sculpted patch belongs to: the one rule that resolving (which
// tiles a patch replaces) and building (which mesh each Geometry joins) share.
#include <optional>
#include <osg/Geometry>
#include <osg/Node>
#include <set>

#include "runtime/tile_key.h"

namespace r3dm {

// The finest tile a Geometry of a patch belongs to: the one named by the Geometry itself, its
// Geode, or the nearest enclosing node (`path` ends at the Geode).
std::optional<TileKey> patch_group_tile(const osg::Geometry& geom, const osg::NodePath& path,
                                        int leaf);
// Every finest tile that some Geometry with vertices belongs to, by that rule.
std::set<TileKey> patch_tiles(osg::Node& patch, int leaf);

}  // namespace r3dm
