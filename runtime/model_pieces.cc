#include "runtime/model_pieces.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <osg/Geode>
#include <osg/Image>
#include <osg/MatrixTransform>
#include <osg/Texture2D>

#include "runtime/kernels/simplify.h"
#include "runtime/model_io.h"
#include "runtime/tile_io.h"

namespace r3dm {

namespace {

class PieceVisitor : public osg::NodeVisitor {
 public:
  explicit PieceVisitor(const osg::Matrixd& placement)
      : osg::NodeVisitor(TRAVERSE_ALL_CHILDREN), placement_(placement) {}
  void apply(osg::Geode& g) override {
    for (unsigned i = 0; i < g.getNumDrawables(); ++i)
      if (osg::Geometry* geom = g.getDrawable(i)->asGeometry()) add(*geom, g.getStateSet());
  }
  void apply(osg::Geometry& g) override { add(g, nullptr); }
  std::vector<ModelPiece> pieces;

 private:
  void add(osg::Geometry& g, osg::StateSet* parent_state) {
    const auto* v = dynamic_cast<const osg::Vec3Array*>(g.getVertexArray());
    if (!v || v->empty()) return;
    ModelPiece p;
    p.tri = triangle_indices(g);
    if (p.tri.empty()) return;
    const osg::Matrixd m = osg::computeLocalToWorld(getNodePath()) * placement_;
    osg::Matrixd inv;
    inv.invert(m);
    for (const osg::Vec3& q : *v) {
      const osg::Vec3d w = osg::Vec3d(q) * m;
      p.xyz.insert(p.xyz.end(), {w.x(), w.y(), w.z()});
    }
    const auto* n = dynamic_cast<const osg::Vec3Array*>(g.getNormalArray());
    if (n && n->size() == v->size()) {
      for (const osg::Vec3& q : *n) {
        // Normals transform with the inverse transpose: row vector n * (M^-1)^T = (M^-1) * n.
        osg::Vec3d t(inv(0, 0) * q.x() + inv(0, 1) * q.y() + inv(0, 2) * q.z(),
                     inv(1, 0) * q.x() + inv(1, 1) * q.y() + inv(1, 2) * q.z(),
                     inv(2, 0) * q.x() + inv(2, 1) * q.y() + inv(2, 2) * q.z());
        t.normalize();
        p.normal.insert(p.normal.end(), {float(t.x()), float(t.y()), float(t.z())});
      }
    }
    const auto* col = dynamic_cast<const osg::Vec4Array*>(g.getColorArray());
    if (col && col->size() == v->size())
      for (const osg::Vec4& q : *col) p.color.insert(p.color.end(), {q.r(), q.g(), q.b(), q.a()});
    else if (col && col->size() == 1)
      for (size_t i = 0; i < v->size(); ++i)
        p.color.insert(p.color.end(), {(*col)[0].r(), (*col)[0].g(), (*col)[0].b(), (*col)[0].a()});
    const auto* uv = dynamic_cast<const osg::Vec2Array*>(g.getTexCoordArray(0));
    if (uv && uv->size() == v->size())
      for (const osg::Vec2& q : *uv) p.uv.insert(p.uv.end(), {q.x(), q.y()});
    osg::StateSet* s = g.getStateSet() ? g.getStateSet() : parent_state;
    p.state = s ? s : new osg::StateSet;
    pieces.push_back(std::move(p));
  }
  osg::Matrixd placement_;
};

osg::ref_ptr<osg::StateSet> halve_textures(const osg::StateSet* s) {
  osg::ref_ptr<osg::StateSet> copy = new osg::StateSet(*s, osg::CopyOp::SHALLOW_COPY);
  for (unsigned unit = 0; unit < s->getTextureAttributeList().size(); ++unit) {
    const auto* tex = dynamic_cast<const osg::Texture2D*>(
        s->getTextureAttribute(unit, osg::StateAttribute::TEXTURE));
    if (!tex || !tex->getImage()) continue;
    const osg::Image* img = tex->getImage();
    osg::ref_ptr<osg::Image> small = new osg::Image(*img, osg::CopyOp::DEEP_COPY_ALL);
    small->scaleImage(std::max(1, img->s() / 2), std::max(1, img->t() / 2), 1);
    osg::ref_ptr<osg::Texture2D> t2 = new osg::Texture2D(*tex, osg::CopyOp::SHALLOW_COPY);
    t2->setImage(small.get());
    copy->setTextureAttributeAndModes(unit, t2.get(), osg::StateAttribute::ON);
  }
  return copy;
}

}  // namespace

Result<std::vector<ModelPiece>> load_model_pieces(const std::string& file,
                                                  const std::array<double, 16>& pl) {
  auto node = read_model(file);
  if (!node.ok()) return node.status();
  std::vector<ModelPiece> pieces = place_model_pieces(**node, pl);
  if (pieces.empty()) return Status::error(file + ": the model has no triangles");
  // The placement comes from the plan (which may be a reviewed file): a vertex it sends out of
  // range would be written as an infinite float or dropped from every tile.
  for (const ModelPiece& p : pieces)
    for (size_t i = 0; i < p.xyz.size(); i += 3)
      for (size_t k = 0; k < 3; ++k)
        if (!std::isfinite(p.xyz[i + k]) || std::fabs(p.xyz[i + k]) > kMaxModelCoordinate) {
          char at[96];
          std::snprintf(at, sizeof at, "(%g, %g, %g)", p.xyz[i], p.xyz[i + 1], p.xyz[i + 2]);
          return Status::input_error(file + ": placed in the dataset, a vertex lies at " + at +
                                     "; placed coordinates must be finite and within +-1e8 m");
        }
  return pieces;
}

std::vector<ModelPiece> place_model_pieces(osg::Node& model, const std::array<double, 16>& pl) {
  osg::Matrixd m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = pl[size_t(c * 4 + r)];
  PieceVisitor v(m);
  model.accept(v);
  return std::move(v.pieces);
}

size_t triangle_count(const std::vector<ModelPiece>& pieces) {
  size_t n = 0;
  for (const ModelPiece& p : pieces) n += p.tri.size() / 3;
  return n;
}

std::vector<ModelPiece> simplify_pieces(const std::vector<ModelPiece>& prev, double ratio,
                                        double error) {
  std::vector<ModelPiece> out;
  for (const ModelPiece& p : prev) {
    ModelPiece q = p;
    q.owner.clear();  // coarser copies go by centroid
    const size_t tris = p.tri.size() / 3, floor_tris = 12;
    if (tris > floor_tris) {
      std::vector<float> f(p.xyz.size());
      double ox = p.xyz[0], oy = p.xyz[1], oz = p.xyz[2];
      for (size_t i = 0; i < p.xyz.size(); i += 3)
        f[i] = float(p.xyz[i] - ox), f[i + 1] = float(p.xyz[i + 1] - oy),
        f[i + 2] = float(p.xyz[i + 2] - oz);
      const size_t target = std::max(floor_tris, size_t(std::floor(double(tris) * ratio)));
      q.tri = simplify_triangles(f, p.tri, target, float(error));
      // A copy that collapsed below the floor would make the model vanish: keep the finer one.
      if (q.tri.size() < 3 * floor_tris) q.tri = p.tri;
    }
    q.state = halve_textures(p.state.get());
    if (!q.tri.empty()) out.push_back(std::move(q));
  }
  return out;
}

std::vector<osg::ref_ptr<osg::Geometry>> pieces_in_tile(const std::vector<ModelPiece>& pieces,
                                                        const TileKey& key, double x0, double y0,
                                                        double x1, double y1,
                                                        const std::array<double, 3>& anchor,
                                                        const std::string& name) {
  std::vector<osg::ref_ptr<osg::Geometry>> out;
  for (const ModelPiece& p : pieces) {
    std::vector<uint32_t> remap(p.xyz.size() / 3, UINT32_MAX), tri;
    std::vector<uint32_t> used;
    for (size_t t = 0; t + 2 < p.tri.size(); t += 3) {
      double cx = 0, cy = 0;
      for (int k = 0; k < 3; ++k)
        cx += p.xyz[3 * p.tri[t + size_t(k)]], cy += p.xyz[3 * p.tri[t + size_t(k)] + 1];
      cx /= 3, cy /= 3;
      if (!p.owner.empty() ? p.owner[t / 3] != key : (cx < x0 || cx >= x1 || cy < y0 || cy >= y1))
        continue;
      for (int k = 0; k < 3; ++k) {
        const uint32_t v = p.tri[t + size_t(k)];
        if (remap[v] == UINT32_MAX) remap[v] = uint32_t(used.size()), used.push_back(v);
        tri.push_back(remap[v]);
      }
    }
    if (tri.empty()) continue;
    osg::ref_ptr<osg::Geometry> g = new osg::Geometry;
    g->setName(name);
    auto* va = new osg::Vec3Array(unsigned(used.size()));
    for (size_t i = 0; i < used.size(); ++i)
      (*va)[i].set(float(p.xyz[3 * used[i]] - anchor[0]), float(p.xyz[3 * used[i] + 1] - anchor[1]),
                   float(p.xyz[3 * used[i] + 2] - anchor[2]));
    g->setVertexArray(va);
    if (!p.normal.empty()) {
      auto* na = new osg::Vec3Array(unsigned(used.size()));
      for (size_t i = 0; i < used.size(); ++i)
        (*na)[i].set(p.normal[3 * used[i]], p.normal[3 * used[i] + 1], p.normal[3 * used[i] + 2]);
      g->setNormalArray(na, osg::Array::BIND_PER_VERTEX);
    }
    if (!p.color.empty()) {
      auto* ca = new osg::Vec4Array(unsigned(used.size()));
      for (size_t i = 0; i < used.size(); ++i)
        (*ca)[i].set(p.color[4 * used[i]], p.color[4 * used[i] + 1], p.color[4 * used[i] + 2],
                     p.color[4 * used[i] + 3]);
      g->setColorArray(ca, osg::Array::BIND_PER_VERTEX);
    }
    if (!p.uv.empty()) {
      auto* ta = new osg::Vec2Array(unsigned(used.size()));
      for (size_t i = 0; i < used.size(); ++i)
        (*ta)[i].set(p.uv[2 * used[i]], p.uv[2 * used[i] + 1]);
      g->setTexCoordArray(0, ta, osg::Array::BIND_PER_VERTEX);
    }
    g->addPrimitiveSet(new osg::DrawElementsUInt(GL_TRIANGLES, tri.begin(), tri.end()));
    g->setStateSet(p.state.get());
    out.push_back(g);
  }
  return out;
}

}  // namespace r3dm
