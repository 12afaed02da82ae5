#pragma once
// Tile files in and out: the OSG scene graph of one R3DM tile file (docs/dataset-format.md),
// built from plain arrays and read back into them. Both .osgb and .ive go through osgDB.
#include <array>
#include <filesystem>
#include <map>
#include <osg/Geometry>
#include <osg/MatrixTransform>
#include <osg/Node>
#include <osg/ref_ptr>
#include <string>
#include <vector>

#include "runtime/dataset.h"
#include "runtime/result.h"

namespace osgDB {
class Options;
}

namespace r3dm {

// The terrain of one tile as arrays: float vertices local to the double-precision anchor.
struct TileMesh {
  TileKey key;
  std::array<double, 3> anchor{0, 0, 0};
  std::vector<float> xyz;         // 3 per vertex, local to anchor
  std::vector<float> uv;          // 2 per vertex, 0..1 over the tile square
  std::vector<uint32_t> indices;  // counter-clockwise triangles
  int texture_size = 0;           // texels per side (square RGB texture), 0 for none
  std::vector<uint8_t> rgb;       // texture_size^2 * 3 bytes, row 0 at v = 0 (south)

  size_t vertex_count() const { return xyz.size() / 3; }
  // Local bounds of the vertices.
  Box3 bounds() const;
};

// Name of the terrain Geometry inside a tile's Geode.
inline constexpr const char* kTerrainGeometryName = "terrain";

// Builds the MatrixTransform map_L_X_Y -> Geode -> Geometry "terrain" (lighting off, texture).
osg::ref_ptr<osg::MatrixTransform> make_tile_transform(const TileMesh& mesh);

// One child of a tile file's PagedLOD: either a file link or in-file leaf transforms.
struct TileFileLayout {
  TileKey key;
  osg::ref_ptr<osg::MatrixTransform> own;                  // shown far
  std::vector<std::string> child_files;                    // near, relative paths (L < leaf-1)
  std::vector<osg::ref_ptr<osg::MatrixTransform>> leaves;  // near, stored in this file
  std::array<double, 3> center{0, 0, 0};                   // world bounding sphere of the tile
  double radius = 0;
};

// Builds the root PagedLOD of a tile file. Range switch: near children within
// kLodRangeFactor * radius of the centre.
inline constexpr double kLodRangeFactor = 3.0;
osg::ref_ptr<osg::Node> make_tile_file(const TileFileLayout& layout);

// The bytes of `node` in format `ext` ("osgb", "ive", "osgt", ...), deterministically: images
// embedded, floats in .osgt with 9 significant digits. Before writing, every PagedLOD's and
// ProxyNode's DatabasePath is cleared and image file names lose their folders, so nothing written
// depends on where the node was read from: a pager resolves children against the file's folder.
Result<std::string> serialize_node(osg::Node& node, const std::string& ext);
// serialize_node, then write_file_atomic: a new file renamed over `file`, never a write into an
// existing one (safe_write.h).
Status write_node(osg::Node& node, const std::filesystem::path& file);

// Parses `bytes`, the contents of `file`, with the osgDB plugin of its extension, from memory and
// under an allocation budget (64 times the size plus 64 MiB): a corrupt array size, or a parse
// that reads past the end again and again, is an input error naming the file instead of an
// 8 GB allocation or a loop of minutes. `options` (null: fresh ones) gets the file's folder as
// its first database path; its ReadFileCallback, if any, sees every further file the parse asks
// osgDB for. The node is not checked (see check_geometries).
Result<osg::ref_ptr<osg::Node>> parse_node(std::string& bytes, const std::filesystem::path& file,
                                           osgDB::Options* options);

// Largest tile file read (bytes); larger is an input error.
inline constexpr uint64_t kMaxTileFileBytes = uint64_t(2) << 30;
// Reads a tile file: a regular file (after symlinks) of at most kMaxTileFileBytes, parsed from
// memory so that it cannot make osgDB open other files; a parse that throws (a corrupt array
// size) and geometry that fails check_geometries are input errors (Status::input()) naming it.
Result<osg::ref_ptr<osg::Node>> read_node(const std::filesystem::path& file);

// Every Geometry below `root` is consistent: a float Vec3Array of finite vertices, per-vertex
// arrays (normals, colours, texture coordinates) as long as it, every primitive's indices in
// range; every texture image of a possible size that its `file_bytes`-long file can hold. The
// first problem found, naming the geometry's transform.
Status check_geometries(osg::Node& root, uint64_t file_bytes);
// The same checks for a model a plugin read (any format), and normals, colours and texture
// coordinates finite too; its texture images may come from other files than the model's and so
// are not bounded by its size. Errors read "corrupt model: <problem>".
Status check_model_geometries(osg::Node& root);

// Every MatrixTransform below `root` by name (a name seen twice maps to the first; see
// find_transforms_all for the full list).
std::map<std::string, osg::MatrixTransform*> find_transforms(osg::Node* root);
std::vector<osg::MatrixTransform*> find_transforms_all(osg::Node* root);

// Reads the terrain of a transform back into arrays: the Geometry named "terrain" of its
// Geode (or its first Geometry). Fails with a message if the structure is not the expected one.
Result<TileMesh> read_tile_mesh(const osg::MatrixTransform& t);

// The triangles of a Geometry as vertex indices (strips, fans and quads expanded).
std::vector<uint32_t> triangle_indices(const osg::Geometry& g);

// Bounds of every vertex of every Geometry below a node, in the node's own coordinates
// (transforms inside it are not applied: for a tile transform, local to its anchor).
Box3 geometry_bounds(osg::Node& node);

// Triangle and vertex counts of all Geometries below a node (terrain and anything added).
struct MeshCounts {
  size_t vertices = 0, triangles = 0, geometries = 0;
};
MeshCounts count_meshes(osg::Node* root);

}  // namespace r3dm
