#pragma once
// Inserted models as triangle pieces in dataset coordinates, and their per-tile geometry.
#include <array>
#include <osg/Geometry>
#include <osg/Node>
#include <osg/StateSet>
#include <osg/ref_ptr>
#include <string>
#include <vector>

#include "runtime/result.h"
#include "runtime/tile_key.h"

namespace r3dm {

// One drawable of a model, placed: positions in dataset coordinates (double), unit normals,
// per-vertex colours and texture coordinates where the model has them, and its state (textures,
// materials).
struct ModelPiece {
  osg::ref_ptr<osg::StateSet> state;
  std::vector<double> xyz;
  std::vector<float> normal, color, uv;  // 3, 4, 2 per vertex, or empty
  std::vector<uint32_t> tri;
  // The tile each triangle belongs to, where that is not simply the tile of its centroid (a
  // patch's new geometry stays with a patched tile); empty: by centroid.
  std::vector<TileKey> owner;
};

// Loads `file` and places it with the column-major model -> dataset matrix. Normals go through
// the inverse transpose and are renormalised.
Result<std::vector<ModelPiece>> load_model_pieces(const std::string& file,
                                                  const std::array<double, 16>& placement);
// The same for a model already read (empty when it has no triangles).
std::vector<ModelPiece> place_model_pieces(osg::Node& model,
                                           const std::array<double, 16>& placement);

// The copy for a coarser level: at most `ratio` of `previous`'s triangles (never below a floor of
// 12 per piece), simplified with an error of about `error` metres; textures halved.
std::vector<ModelPiece> simplify_pieces(const std::vector<ModelPiece>& previous, double ratio,
                                        double error);

// The triangles of the pieces whose centroid lies in [x0, x1) x [y0, y1), as Geometries local
// to `anchor`, named `name`. Each triangle goes to exactly one tile, so a model across tile
// borders renders complete; the tile's bounds grow to contain the triangles it got.
std::vector<osg::ref_ptr<osg::Geometry>> pieces_in_tile(const std::vector<ModelPiece>& pieces,
                                                        const TileKey& key, double x0, double y0,
                                                        double x1, double y1,
                                                        const std::array<double, 3>& anchor,
                                                        const std::string& name);

size_t triangle_count(const std::vector<ModelPiece>& pieces);

}  // namespace r3dm
