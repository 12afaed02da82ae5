#include "runtime/model_io.h"

#include <osg/ComputeBoundsVisitor>
#include <osgDB/ReadFile>

#include <filesystem>

#include "runtime/fsutil.h"
#include "runtime/gltf_io.h"

namespace r3dm {

Result<osg::ref_ptr<osg::Node>> read_model(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return Status::error(path + ": model file not found");
  if (is_gltf_path(path)) return read_gltf(path);  // tinygltf, not osgDB (runtime/gltf_io.h)
  // OSG's OBJ reader turns models from y-up to z-up by itself; r3dm-edit reads them as written
  // and applies the manifest's up_axis instead, so one rule holds for every format.
  const std::string ext = lowercase_extension(path);
  osg::ref_ptr<osgDB::Options> opt = new osgDB::Options(ext == ".obj" ? "noRotation" : "");
  osg::ref_ptr<osg::Node> n = osgDB::readRefNodeFile(path, opt.get());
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
