#pragma once
// Reading inserted models through osgDB: what the plan needs (bounds) and the build uses.
#include <filesystem>
#include <osg/Node>
#include <osg/ref_ptr>
#include <string>

#include "runtime/dataset.h"
#include "runtime/result.h"

namespace r3dm {

struct ModelReadOptions {
  // Real path every file osgDB opens for this model (the model, ProxyNode children, external
  // images, OBJ material libraries and textures) must resolve inside; empty: anywhere.
  std::filesystem::path root;
};

// Loads a model file with osgDB (any format a plugin reads); an error names the file. The model
// must be a regular file within the model size limit (runtime/input_file.h); OBJ files pass
// check_obj_file first (runtime/obj_check.h); every further file osgDB is asked to open goes
// through a ReadFileCallback that applies the same rules (and `options.root`).
Result<osg::ref_ptr<osg::Node>> read_model(const std::string& path,
                                           const ModelReadOptions& options = {});
// Axis-aligned bounds of every vertex of the model, in its own coordinates (transforms applied).
Result<Box3> model_bounds(const osg::Node& model);

}  // namespace r3dm
