#pragma once
// One tile's terrain while a build edits it, and the per-tile steps on it: the edit's boundary
// inserted, a height function applied, the arrays written back into the tile's Geometry.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <osg/MatrixTransform>
#include <vector>

#include "runtime/kernels/boundary_insert.h"
#include "runtime/kernels/boundary_pass.h"
#include "runtime/kernels/height_ops.h"
#include "runtime/kernels/vertex_buckets.h"
#include "runtime/plan.h"
#include "runtime/tile_io.h"

namespace r3dm::exec {

using Segments = std::vector<std::array<std::array<double, 2>, 2>>;

// A tile's terrain, in world coordinates, with what is needed to write it back.
struct TileWork {
  TileMesh original;  // as read
  WorldMesh mesh;     // being edited
  size_t moved = 0;   // original vertices whose z changed
  size_t added_triangles = 0;
  bool replaced = false;  // a patch replaced the whole mesh
  // Boundaries already in `mesh` (insert_ahead): edit_tile does not insert them again.
  std::vector<const Segments*> inserted;
  // Vertices thin_flat took out (unreferenced now); store() leaves them out of the file.
  std::vector<uint8_t> removed;
  // How the last edit that reached each vertex did (apply_heights): 0 not at all, 1 in a blend
  // band, 2 inside a footprint (weight 1). thin_flat spends its budget only where a band moved
  // the surface.
  std::vector<uint8_t> touch;
  // Where set, the mesh's vertices bucketed (made for a run of edits that move no vertex in the
  // plane; apply_heights ignores buckets of another vertex count).
  std::shared_ptr<const VertexBuckets> buckets;
  // Pieces of edit boundaries the boundary pass could not insert (BoundaryPassStats::
  // walk_failures): the mesh does not follow those edits there, so the build must not publish it.
  size_t boundary_failures = 0;
  uint8_t touch_at(size_t v) const { return v < touch.size() ? touch[v] : 0; }

  // Original vertex v (< original.vertex_count()) has the height it was read with.
  bool z_as_read(size_t v) const {
    return mesh.z[v] == original.anchor[2] + double(original.xyz[3 * v + 2]);
  }
  // Vertex v goes into the file: thin_flat did not take it out.
  bool kept(size_t v) const { return v >= removed.size() || !removed[v]; }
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

// Splits the tile's mesh along every edit boundary in `boundaries` (one list of segments per
// edit) that reaches the tile, all in one pass (insert_boundaries, runtime/kernels/
// boundary_pass.h): one triangulation for all of a tile's edits, no scan per segment.
void insert_edit_boundaries(TileWork& w, const std::vector<const Segments*>& boundaries,
                            const std::array<double, 4>& tile_box);

// Applies `z_of` to every vertex the operator may touch (after its boundary is inserted).
template <class ZFn>
void apply_heights(TileWork& w, const HeightOp& op, ZFn z_of) {
  const std::array<double, 4> b = op.bounds();  // weight 0 outside: skip the ring distances
  auto at = [&](size_t v) {
    const double x = w.mesh.x[v], y = w.mesh.y[v];
    if (x < b[0] || x > b[2] || y < b[1] || y > b[3]) return;
    const double weight = op.weight(x, y);
    if (!(weight > 0)) return;
    const double z = z_of(w.mesh.x[v], w.mesh.y[v], w.mesh.z[v]);
    // (A vertex on or snapped onto a band's outer edge has a weight of nearly 0: it counts as
    // reached only if its height changed by more than 1 µm, else its triangles beyond the band
    // would be thinned as if they were in it.)
    if (w.touch.size() < w.mesh.size()) w.touch.resize(w.mesh.size(), 0);
    const bool moved = std::fabs(z - w.mesh.z[v]) > 1e-6;
    // The last edit that reached v says what its height is now: a band of a later edit that
    // crosses an earlier footprint makes the ground there a blend again, no longer flat.
    if (weight >= 1 || moved) w.touch[v] = weight >= 1 ? 2 : 1;
    w.mesh.z[v] = z;
  };
  // (Each vertex on its own: the order they are visited in cannot change the result.)
  if (w.buckets && w.buckets->count() == w.mesh.size())
    w.buckets->visit(b, at);
  else
    for (size_t v = 0; v < w.mesh.size(); ++v) at(v);
}

// All the boundaries of a tile's edits (or of a run of them between patches) inserted ahead,
// in one pass, less the parts a later flatten hides (clip_covered, runtime/kernels/
// covered_clip.h; ops[i]: boundaries[i]'s operator); the edits' edit_tile then only apply their
// operators. Replaces w.inserted.
void insert_ahead(TileWork& w, const std::vector<const Segments*>& boundaries,
                  const std::array<double, 4>& tile_box, const std::vector<const HeightOp*>& ops);

// One edit on the tile: its boundary segments inserted where they reach the tile (unless
// insert_ahead did), then `z_of` applied to every vertex the edit may touch.
template <class ZFn>
void edit_tile(TileWork& w, const Segments& segments, const HeightOp& op,
               const std::array<double, 4>& tile_box, ZFn z_of) {
  if (std::find(w.inserted.begin(), w.inserted.end(), &segments) == w.inserted.end())
    insert_edit_boundaries(w, {&segments}, tile_box);
  apply_heights(w, op, z_of);
}

// After a tile's edits: vertices the edits moved or added are removed where the surface does
// not need them (thin_within, runtime/kernels/flat_merge.h), their holes filled again. In a blend
// band (and inside footprints unless `exact_insides`, the finest level's setting) where the
// surface stays within `budget` metres of the edited one; inside footprints at the finest level
// and where no edit reached (the new vertices of a band's outer edge) only where it stays the
// same within 1 µm, so flattened ground stays exact and the ground beyond the bands untouched.
// A triangle between a footprint's edge and unmoved ground (across a band, or a wall) has the
// band's budget though its corners are exact: the footprint's edge vertices can go.
// Vertices no edit moved stay. Not for a patched tile: a sculpted mesh is the user's.
void thin_flat(TileWork& w, const std::array<double, 4>& tile_box, double budget,
               bool exact_insides);

// w.mesh without the vertices thin_flat took out (indices remapped, order kept): the mesh the
// tile file gets.
WorldMesh live_mesh(const TileWork& w);

// Inserts points as vertices of a coarse tile (insert_points, runtime/kernels/point_insert.h),
// clear of the border band, flipping edges around them where the surface moves by at most
// `max_dz`.
void insert_level_points(TileWork& w, const std::vector<std::array<double, 2>>& points,
                         const std::array<double, 4>& tile_box, double max_dz);

// Writes the edited arrays back into the transform's terrain Geometry. Original vertices keep
// their exact float values unless their height changed; vertices in `removed` are left out.
void store(TileWork& w, osg::MatrixTransform& t);

}  // namespace r3dm::exec
