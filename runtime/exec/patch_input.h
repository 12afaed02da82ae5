#pragma once
// A patch edit's sculpted file read back: split by tile names into one welded mesh per finest
// tile, and the geometry that is no longer terrain (a modelled building) split off as model pieces.
#include <array>
#include <map>
#include <vector>

#include "runtime/kernels/boundary_insert.h"
#include "runtime/model_pieces.h"
#include "runtime/patch_groups.h"
#include "runtime/plan.h"
#include "runtime/result.h"

namespace r3dm::exec {

// Every Geometry goes to the tile named by itself, its Geode or the nearest enclosing node (extra
// groups, several Geodes, split Geometries are all fine); positions get the extract's origin back
// and are welded per tile; triangles face up. Error if a tile of the edit has no geometry.
Status load_patch(const Plan& plan, size_t index, const PatchOp& op,
                  std::map<TileKey, WorldMesh>& out);

// Removes from `w` every connected piece that does not reach the tile square `sq`'s border and
// returns them as model pieces (with an empty state set).
std::vector<ModelPiece> split_new_geometry(WorldMesh& w, const std::array<double, 4>& sq);

}  // namespace r3dm::exec
