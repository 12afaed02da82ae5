#pragma once
// Reading inserted models through osgDB: what the plan needs (bounds) and the build uses.
#include <filesystem>
#include <osg/Node>
#include <osg/ref_ptr>
#include <string>
#include <vector>

#include "runtime/dataset.h"
#include "runtime/result.h"

namespace r3dm {

struct ModelReadOptions {
  // Real path every file osgDB opens for this model (the model, ProxyNode children, external
  // images, OBJ material libraries and textures) must resolve inside; empty: anywhere.
  std::filesystem::path root;
  // When set: gets the real path of every further file the model was read with (material
  // libraries, textures, external images), sorted, each once: what the model's content is.
  std::vector<std::string>* files_read = nullptr;
};

// Largest |x|, |y| or |z| of a model's vertex, in its own coordinates (its transforms applied)
// and placed in the dataset: the bound of projected positions. Beyond it a model is a mistake
// (or hostile), and its extent would make a plan walk millions of tiles.
inline constexpr double kMaxModelCoordinate = 1e8;
// Largest extent (x, y or z) of a placed model in metres: 100 km. A larger one is a unit mistake
// (or hostile): planning it would walk the tiles of a whole country at every level.
inline constexpr double kMaxModelExtent = 1e5;

// Loads a model file with osgDB (any format a plugin reads) or tinygltf; an error names the file.
// The model must be a regular file within the model size limit (runtime/input_file.h); OBJ files
// pass check_obj_file first (runtime/obj_check.h), PLY files check_ply_file (runtime/
// ply_check.h); OSG-native files (.osgb .osgt .osg .ive) are parsed from memory under an
// allocation budget (tile_io.h parse_node), other formats by their plugin under the same budget;
// every further file osgDB is asked to open goes through a ReadFileCallback that applies the same
// rules (and `options.root`), and must exist. A file named relative is looked for along the
// reader's database path (the model's folder) only, never in the working folder: the same model
// reads the same bytes from anywhere. Before the node is returned (and before anything computes a
// bound on it): every vertex, after the model's own transforms, is finite and within
// kMaxModelCoordinate (at most 10^6 node instances are walked), and every geometry passes
// check_model_geometries (tile_io.h: indices within the vertex array, per-vertex arrays as long
// as it). Those two are input errors (Status::input()).
Result<osg::ref_ptr<osg::Node>> read_model(const std::string& path,
                                           const ModelReadOptions& options = {});
// The model formats read_model reads (lowercase extensions): those of osgDB plugins packaged with
// Debian's OpenSceneGraph, and glTF 2.0 (.gltf, .glb) through tinygltf.
const std::vector<std::string>& model_formats();

// The further files the model at `path` is read with (ModelReadOptions::files_read), each as
// (its name from the model's folder, its real path); empty for a file not in model_formats(),
// and when the model cannot be read or names none. What a review shows beside the model's own
// bytes.
std::vector<std::pair<std::string, std::string>> model_side_files(const std::string& path);

// Axis-aligned bounds of every vertex of the model, in its own coordinates (transforms applied),
// computed in double; an error for a model without vertices or one that read_model refuses.
Result<Box3> model_bounds(const osg::Node& model);

}  // namespace r3dm
