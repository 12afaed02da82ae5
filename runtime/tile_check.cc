// The consistency checks every tile file read passes (tile_io.h check_geometries): what a
// corrupt or hostile file could hold that would make later code read out of bounds.
#include <algorithm>
#include <cmath>
#include <osg/Geode>
#include <osg/Geometry>
#include <osg/Image>
#include <osg/Texture2D>
#include <string>

#include "runtime/tile_io.h"

namespace r3dm {

namespace {
// True when every value of a float array (normals, colours, texture coordinates) is finite.
bool finite_floats(const osg::Array* a) {
  if (!a || a->getDataType() != GL_FLOAT || !a->getDataPointer()) return true;
  const auto* f = static_cast<const float*>(a->getDataPointer());
  for (size_t i = 0, n = a->getTotalDataSize() / sizeof(float); i < n; ++i)
    if (!std::isfinite(f[i])) return false;
  return true;
}

// The first inconsistency of one Geometry, or "". `model`: normals, colours and texture
// coordinates must be finite too (a plugin's own normals of a NaN vertex are NaN), and a geometry
// with neither vertices nor primitives (which some plugins leave) is nothing, not an error.
std::string geometry_problem(const osg::Geometry& g, bool model) {
  const osg::Array* va = g.getVertexArray();
  if (!va && model && g.getNumPrimitiveSets() == 0) return "";
  if (!va) return "has no vertex array";
  const auto* v = dynamic_cast<const osg::Vec3Array*>(va);
  if (!v) return "vertices are not a float Vec3Array";
  const size_t n = v->size();
  for (const osg::Vec3& p : *v)
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z()))
      return "has a non-finite vertex";
  auto per_vertex = [n](const osg::Array* a) {
    return !a || a->getBinding() != osg::Array::BIND_PER_VERTEX || a->getNumElements() == n;
  };
  if (!per_vertex(g.getNormalArray())) return "normal array length differs from the vertex count";
  if (!per_vertex(g.getColorArray())) return "colour array length differs from the vertex count";
  for (unsigned u = 0; u < g.getNumTexCoordArrays(); ++u)
    if (!per_vertex(g.getTexCoordArray(u)))
      return "texture coordinate array length differs from the vertex count";
  if (model) {
    if (!finite_floats(g.getNormalArray())) return "has a non-finite normal";
    if (!finite_floats(g.getColorArray())) return "has a non-finite colour";
    for (unsigned u = 0; u < g.getNumTexCoordArrays(); ++u)
      if (!finite_floats(g.getTexCoordArray(u))) return "has a non-finite texture coordinate";
  }
  for (unsigned i = 0; i < g.getNumPrimitiveSets(); ++i) {
    const osg::PrimitiveSet* ps = g.getPrimitiveSet(i);
    if (const auto* da = dynamic_cast<const osg::DrawArrays*>(ps)) {
      if (da->getFirst() < 0 || da->getCount() < 0 ||
          size_t(da->getFirst()) + size_t(da->getCount()) > n)
        return "draw range beyond the vertex array";
      continue;
    }
    if (const auto* dl = dynamic_cast<const osg::DrawArrayLengths*>(ps)) {
      size_t total = size_t(std::max(0, dl->getFirst()));
      for (int len : *dl) total += size_t(std::max(0, len));
      if (dl->getFirst() < 0 || total > n) return "draw range beyond the vertex array";
      continue;
    }
    if (const auto* de = dynamic_cast<const osg::DrawElements*>(ps)) {
      for (unsigned k = 0; k < de->getNumIndices(); ++k)
        if (de->index(k) >= n) return "triangle index out of range";
      continue;
    }
    return "has a primitive set of an unknown type";
  }
  return "";
}

// The first inconsistency of the images of a state set: a size its data cannot hold (and, with
// `file_bytes` non-zero, a size beyond the file the images came from).
std::string image_problem(const osg::StateSet* ss, uint64_t file_bytes) {
  if (!ss) return "";
  for (unsigned u = 0; u < ss->getTextureAttributeList().size(); ++u) {
    const auto* tex =
        dynamic_cast<const osg::Texture*>(ss->getTextureAttribute(u, osg::StateAttribute::TEXTURE));
    if (!tex) continue;
    for (unsigned i = 0; i < tex->getNumImages(); ++i) {
      const osg::Image* img = tex->getImage(i);
      if (!img) continue;
      if (img->s() < 1 || img->t() < 1 || img->r() < 1 || img->s() > 65536 || img->t() > 65536 ||
          img->r() > 65536 || !img->data())
        return "has a texture image of impossible size";
      // The pixels came from the file: an image larger than the file is a corrupt header.
      if (file_bytes && uint64_t(img->getTotalSizeInBytesIncludingMipmaps()) > file_bytes)
        return "has a texture image larger than the file";
    }
  }
  return "";
}
// The first problem below `root`; `file_bytes` as for image_problem, `model` as for
// geometry_problem.
std::string scene_problem(osg::Node& root, uint64_t file_bytes, bool model) {
  struct V : osg::NodeVisitor {
    V() : osg::NodeVisitor(TRAVERSE_ALL_CHILDREN) {}
    void apply(osg::Node& n) override {
      if (problem.empty()) {
        const std::string p = image_problem(n.getStateSet(), file_bytes);
        if (!p.empty()) problem = "node '" + n.getName() + "' " + p;
      }
      traverse(n);
    }
    void apply(osg::Geometry& g) override {
      if (!problem.empty()) return;
      if (const std::string p = image_problem(g.getStateSet(), file_bytes); !p.empty()) {
        problem = "geometry '" + g.getName() + "' " + p;
        return;
      }
      const std::string p = geometry_problem(g, model);
      if (p.empty()) return;
      std::string where = g.getName().empty() ? "a geometry" : "geometry '" + g.getName() + "'";
      for (auto it = getNodePath().rbegin(); it != getNodePath().rend(); ++it)
        if (dynamic_cast<osg::MatrixTransform*>(*it)) {
          where += " of transform '" + (*it)->getName() + "'";
          break;
        }
      problem = where + " " + p;
    }
    std::string problem;
    uint64_t file_bytes = 0;
    bool model = false;
  } v;
  v.file_bytes = file_bytes;
  v.model = model;
  root.accept(v);
  return v.problem;
}
}  // namespace

Status check_geometries(osg::Node& root, uint64_t file_bytes) {
  // A tile file embeds its textures: an image larger than the file is a corrupt header. (0 would
  // switch that check off; no tile file is empty.)
  const std::string p = scene_problem(root, std::max<uint64_t>(file_bytes, 1), false);
  if (!p.empty()) return Status::error("corrupt tile file: " + p);
  return {};
}

Status check_model_geometries(osg::Node& root) {
  const std::string p = scene_problem(root, 0, true);
  if (!p.empty()) return Status::error("corrupt model: " + p);
  return {};
}

}  // namespace r3dm
