// The consistency checks every tile file read passes (tile_io.h check_geometries): what a
// corrupt or hostile file could hold that would make later code read out of bounds.
#include <cmath>
#include <osg/Geode>
#include <osg/Geometry>
#include <osg/Image>
#include <osg/Texture2D>
#include <string>

#include "runtime/tile_io.h"

namespace r3dm {

namespace {
// The first inconsistency of one Geometry, or "".
std::string geometry_problem(const osg::Geometry& g) {
  const osg::Array* va = g.getVertexArray();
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

// The first inconsistency of the images of a state set: a size its data cannot hold.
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
      if (uint64_t(img->getTotalSizeInBytesIncludingMipmaps()) > file_bytes)
        return "has a texture image larger than the file";
    }
  }
  return "";
}
}  // namespace

Status check_geometries(osg::Node& root, uint64_t file_bytes) {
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
      const std::string p = geometry_problem(g);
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
  } v;
  v.file_bytes = file_bytes;
  root.accept(v);
  if (!v.problem.empty()) return Status::error("corrupt tile file: " + v.problem);
  return {};
}

}  // namespace r3dm
