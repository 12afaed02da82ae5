#pragma once
// Reading inserted models through osgDB: what the plan needs (bounds) and the build uses.
#include <osg/Node>
#include <osg/ref_ptr>

#include <string>

#include "runtime/dataset.h"
#include "runtime/result.h"

namespace r3dm {

// Loads a model file with osgDB (any format a plugin reads); an error names the file.
Result<osg::ref_ptr<osg::Node>> read_model(const std::string& path);
// Axis-aligned bounds of every vertex of the model, in its own coordinates (transforms applied).
Result<Box3> model_bounds(const osg::Node& model);

}  // namespace r3dm
