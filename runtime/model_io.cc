#include "runtime/model_io.h"

#include <osg/ComputeBoundsVisitor>
#include <osgDB/ReadFile>

#include <filesystem>

namespace r3dm {

Result<osg::ref_ptr<osg::Node>> read_model(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return Status::error(path + ": model file not found");
  osg::ref_ptr<osg::Node> n = osgDB::readRefNodeFile(path);
  if (!n) return Status::error(path + ": osgDB cannot read this model (is the plugin for its format installed?)");
  return n;
}

Result<Box3> model_bounds(const osg::Node& model) {
  osg::ComputeBoundsVisitor cb;
  const_cast<osg::Node&>(model).accept(cb);
  const osg::BoundingBox& b = cb.getBoundingBox();
  if (!b.valid()) return Status::error("model has no geometry");
  Box3 out;
  out.min = {b.xMin(), b.yMin(), b.zMin()};
  out.max = {b.xMax(), b.yMax(), b.zMax()};
  return out;
}

}  // namespace r3dm
