#include "runtime/texture_atlas.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <map>
#include <osg/Image>
#include <osg/Texture2D>
#include <set>

namespace r3dm {

namespace {

constexpr int kPad = 2;

const osg::Texture2D* single_texture(const osg::StateSet* s) {
  if (!s || s->getTextureAttributeList().size() != 1) return nullptr;
  const auto* t =
      dynamic_cast<const osg::Texture2D*>(s->getTextureAttribute(0, osg::StateAttribute::TEXTURE));
  const osg::Image* img = t ? t->getImage() : nullptr;
  if (!img || !img->data() || img->getDataType() != GL_UNSIGNED_BYTE || img->r() != 1)
    return nullptr;
  if (img->getPixelFormat() != GL_RGB && img->getPixelFormat() != GL_RGBA) return nullptr;
  return t;
}

bool uv_in_unit_square(const osg::Geometry& g) {
  const auto* uv = dynamic_cast<const osg::Vec2Array*>(g.getTexCoordArray(0));
  if (!uv) return false;
  for (const osg::Vec2& q : *uv)
    if (q.x() < -1e-4f || q.x() > 1 + 1e-4f || q.y() < -1e-4f || q.y() > 1 + 1e-4f) return false;
  return true;
}

// The state without its texture: what must match for two Geometries to share a StateSet.
osg::ref_ptr<osg::StateSet> without_texture(const osg::StateSet* s) {
  osg::ref_ptr<osg::StateSet> c = new osg::StateSet(*s, osg::CopyOp::SHALLOW_COPY);
  c->removeTextureAttribute(0, osg::StateAttribute::TEXTURE);
  c->removeTextureMode(0, GL_TEXTURE_2D);
  return c;
}

}  // namespace

size_t pack_texture_atlas(std::vector<osg::ref_ptr<osg::Geometry>>& geoms, int max_size) {
  // Group candidates by (pixel format, the rest of their state).
  struct Item {
    osg::Geometry* g;
    const osg::Image* img;
  };
  std::vector<std::pair<osg::ref_ptr<osg::StateSet>, std::vector<Item>>> groups;
  for (auto& g : geoms) {
    const osg::Texture2D* t = single_texture(g->getStateSet());
    if (!t || !uv_in_unit_square(*g)) continue;
    osg::ref_ptr<osg::StateSet> rest = without_texture(g->getStateSet());
    bool placed = false;
    for (auto& [key, items] : groups)
      if (key->compare(*rest, true) == 0 &&
          items[0].img->getPixelFormat() == t->getImage()->getPixelFormat()) {
        items.push_back({g.get(), t->getImage()});
        placed = true;
        break;
      }
    if (!placed) groups.push_back({rest, {{g.get(), t->getImage()}}});
  }
  size_t saved = 0;
  for (auto& [rest, items] : groups) {
    // Distinct images only: Geometries already sharing a texture keep sharing it.
    std::vector<const osg::Image*> images;
    for (const Item& it : items)
      if (std::find(images.begin(), images.end(), it.img) == images.end()) images.push_back(it.img);
    std::set<const osg::StateSet*> before;
    for (const Item& it : items) before.insert(it.g->getStateSet());
    if (images.size() < 2) continue;
    // Shelf packing, tallest first (ties by first use: deterministic).
    std::vector<size_t> order(images.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t b) { return images[a]->t() > images[b]->t(); });
    int width = 1;
    for (const osg::Image* im : images) width = std::max(width, im->s() + 2 * kPad);
    int total = 0;
    for (const osg::Image* im : images) total += (im->s() + 2 * kPad) * (im->t() + 2 * kPad);
    while (width * width < total) width *= 2;
    int w = 1;
    while (w < width) w *= 2;
    std::vector<std::array<int, 2>> at(images.size());
    int x = 0, y = 0, shelf = 0;
    for (size_t i : order) {
      const int iw = images[i]->s() + 2 * kPad, ih = images[i]->t() + 2 * kPad;
      if (x + iw > w) x = 0, y += shelf, shelf = 0;
      at[i] = {x + kPad, y + kPad};
      x += iw;
      shelf = std::max(shelf, ih);
    }
    int h = 1;
    while (h < y + shelf) h *= 2;
    if (w > max_size || h > max_size) continue;
    const GLenum fmt = images[0]->getPixelFormat();
    const int bpp = fmt == GL_RGBA ? 4 : 3;
    osg::ref_ptr<osg::Image> atlas = new osg::Image;
    atlas->allocateImage(w, h, 1, fmt, GL_UNSIGNED_BYTE);
    std::memset(atlas->data(), 0, size_t(w) * size_t(h) * size_t(bpp));
    for (size_t i = 0; i < images.size(); ++i) {
      const osg::Image* im = images[i];
      for (int r = -kPad; r < im->t() + kPad; ++r)
        for (int c = -kPad; c < im->s() + kPad; ++c) {
          const int sr = std::clamp(r, 0, im->t() - 1), sc = std::clamp(c, 0, im->s() - 1);
          std::memcpy(atlas->data(at[i][0] + c, at[i][1] + r), im->data(sc, sr), size_t(bpp));
        }
    }
    atlas->setFileName("r3dm-edit-atlas");
    osg::ref_ptr<osg::Texture2D> tex = new osg::Texture2D(atlas.get());
    tex->setWrap(osg::Texture::WRAP_S, osg::Texture::CLAMP_TO_EDGE);
    tex->setWrap(osg::Texture::WRAP_T, osg::Texture::CLAMP_TO_EDGE);
    tex->setFilter(osg::Texture::MIN_FILTER, osg::Texture::LINEAR);
    tex->setFilter(osg::Texture::MAG_FILTER, osg::Texture::LINEAR);
    osg::ref_ptr<osg::StateSet> shared = new osg::StateSet(*rest, osg::CopyOp::SHALLOW_COPY);
    shared->setTextureAttributeAndModes(0, tex.get(), osg::StateAttribute::ON);
    for (const Item& it : items) {
      const size_t i = size_t(std::find(images.begin(), images.end(), it.img) - images.begin());
      auto* uv = static_cast<osg::Vec2Array*>(it.g->getTexCoordArray(0));
      auto* out = new osg::Vec2Array(unsigned(uv->size()));
      for (size_t k = 0; k < uv->size(); ++k)
        (*out)[k].set(float((at[i][0] + double((*uv)[k].x()) * it.img->s()) / w),
                      float((at[i][1] + double((*uv)[k].y()) * it.img->t()) / h));
      it.g->setTexCoordArray(0, out, osg::Array::BIND_PER_VERTEX);
      it.g->setStateSet(shared.get());
    }
    saved += before.size() - 1;
  }
  return saved;
}

}  // namespace r3dm
