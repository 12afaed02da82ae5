#include "runtime/texture_atlas.h"

#include <gtest/gtest.h>

#include <cstring>
#include <osg/Image>
#include <osg/Material>
#include <osg/Texture2D>
#include <set>

namespace r3dm {
namespace {

osg::ref_ptr<osg::Geometry> textured_quad(int size, uint8_t r, uint8_t g, uint8_t b,
                                          float umax = 1.0f) {
  osg::ref_ptr<osg::Image> img = new osg::Image;
  img->allocateImage(size, size, 1, GL_RGB, GL_UNSIGNED_BYTE);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      uint8_t* p = img->data(x, y);
      p[0] = r, p[1] = uint8_t(g + x), p[2] = uint8_t(b + y);  // a gradient: positions matter
    }
  osg::ref_ptr<osg::Geometry> geom = new osg::Geometry;
  auto* v = new osg::Vec3Array;
  v->push_back({0, 0, 0}), v->push_back({1, 0, 0}), v->push_back({1, 1, 0});
  geom->setVertexArray(v);
  auto* uv = new osg::Vec2Array;
  uv->push_back({0, 0}), uv->push_back({umax, 0}), uv->push_back({umax, 1});
  geom->setTexCoordArray(0, uv, osg::Array::BIND_PER_VERTEX);
  geom->addPrimitiveSet(new osg::DrawArrays(GL_TRIANGLES, 0, 3));
  geom->getOrCreateStateSet()->setTextureAttributeAndModes(0, new osg::Texture2D(img.get()),
                                                           osg::StateAttribute::ON);
  return geom;
}

// The atlas texel a remapped coordinate points at (nearest).
const uint8_t* sample(const osg::Geometry& g, size_t vertex, float du, float dv) {
  const auto* tex = static_cast<const osg::Texture2D*>(
      g.getStateSet()->getTextureAttribute(0, osg::StateAttribute::TEXTURE));
  const osg::Image* img = tex->getImage();
  const osg::Vec2 uv = (*static_cast<const osg::Vec2Array*>(g.getTexCoordArray(0)))[vertex];
  return img->data(int(uv.x() * float(img->s()) + du), int(uv.y() * float(img->t()) + dv));
}

TEST(TextureAtlas, PacksTexturesIntoOneStateSetAndRemapsCoordinates) {
  std::vector<osg::ref_ptr<osg::Geometry>> g = {
      textured_quad(8, 200, 10, 20), textured_quad(16, 50, 100, 30), textured_quad(4, 90, 0, 0)};
  EXPECT_EQ(pack_texture_atlas(g), 2u);
  std::set<const osg::StateSet*> states;
  for (auto& x : g) states.insert(x->getStateSet());
  EXPECT_EQ(states.size(), 1u);
  // Each quad's (0, 0) corner still reads its own first texel; (1, 1) its last.
  const uint8_t* p = sample(*g[0], 0, 0.5f, 0.5f);
  EXPECT_EQ(p[0], 200);
  EXPECT_EQ(p[1], 10);
  p = sample(*g[1], 2, -0.5f, -0.5f);
  EXPECT_EQ(p[0], 50);
  EXPECT_EQ(p[1], 100 + 15);
  EXPECT_EQ(p[2], 30 + 15);
  p = sample(*g[2], 1, -0.5f, 0.5f);
  EXPECT_EQ(p[0], 90);
}

TEST(TextureAtlas, LeavesRepeatingAndDifferentlyLitGeometriesAlone) {
  std::vector<osg::ref_ptr<osg::Geometry>> g = {textured_quad(8, 1, 2, 3),
                                                textured_quad(8, 4, 5, 6, 3.0f)};  // second repeats
  EXPECT_EQ(pack_texture_atlas(g), 0u);
  std::vector<osg::ref_ptr<osg::Geometry>> h = {textured_quad(8, 1, 2, 3),
                                                textured_quad(8, 4, 5, 6)};
  h[1]->getStateSet()->setAttribute(new osg::Material);  // a different material: not the same state
  EXPECT_EQ(pack_texture_atlas(h), 0u);
  EXPECT_NE(h[0]->getStateSet(), h[1]->getStateSet());
}

}  // namespace
}  // namespace r3dm
