#pragma once
// One tile's terrain while a build edits it, and the per-tile steps on it: the edit's boundary
// inserted, a height function applied, the arrays written back into the tile's Geometry.
#include <array>
#include <cstdint>
#include <osg/MatrixTransform>
#include <vector>

#include "runtime/kernels/boundary_insert.h"
#include "runtime/kernels/height_ops.h"
#include "runtime/plan.h"
#include "runtime/tile_io.h"

namespace r3dm::exec {

// A tile's terrain, in world coordinates, with what is needed to write it back.
struct TileWork {
  TileMesh original;  // as read
  WorldMesh mesh;     // being edited
  size_t moved = 0;   // original vertices whose z changed
  size_t added_triangles = 0;
  bool replaced = false;  // a patch replaced the whole mesh
};

// The triangles of a mesh as position triplets rounded to 0.1 mm, each rotated to start at its
// smallest corner, sorted: equal when two meshes describe the same surface whatever the vertex
// order or duplication a modelling tool's round trip introduced.
std::vector<std::array<int64_t, 9>> triangle_set(const WorldMesh& m,
                                                 const std::array<double, 3>& origin);
// Vertices on the tile square's border, rounded to 0.1 mm: what neighbours must agree on.
std::vector<std::array<int64_t, 3>> border_set(const WorldMesh& m, const std::array<double, 4>& sq);

TileWork load_work(const TileMesh& m);

// The tile's transform sits at its anchor (the centre of its square at z = 0, docs/dataset-
// format.md) within 1 mm; else the file is corrupt (a flipped bit in the matrix) and an edit
// would land in the wrong place. An input error naming `where`.
Status check_anchor(const TileGrid& g, const TileKey& k, const std::array<double, 3>& t,
                    const std::string& where);

// True when the work is the tile as read: same vertices, heights and triangles.
bool unchanged(const TileWork& w);

using Segments = std::vector<std::array<std::array<double, 2>, 2>>;

// Splits along the edit's boundary segments where they cross the tile, then applies `z_of` to
// every vertex the edit may touch.
template <class ZFn>
void edit_tile(TileWork& w, const Segments& segments, const HeightOp& op,
               const std::array<double, 4>& tile_box, ZFn z_of) {
  for (const auto& s : segments) {
    const double x0 = std::min(s[0][0], s[1][0]), x1 = std::max(s[0][0], s[1][0]);
    const double y0 = std::min(s[0][1], s[1][1]), y1 = std::max(s[0][1], s[1][1]);
    if (x1 < tile_box[0] || x0 > tile_box[2] || y1 < tile_box[1] || y0 > tile_box[3]) continue;
    insert_segment(w.mesh, s[0], s[1]);
  }
  for (size_t v = 0; v < w.mesh.size(); ++v) {
    if (!op.touches(w.mesh.x[v], w.mesh.y[v])) continue;
    w.mesh.z[v] = z_of(w.mesh.x[v], w.mesh.y[v], w.mesh.z[v]);
  }
}

// Writes the edited arrays back into the transform's terrain Geometry. Original vertices keep
// their exact float values unless their height changed.
void store(TileWork& w, osg::MatrixTransform& t);

}  // namespace r3dm::exec
