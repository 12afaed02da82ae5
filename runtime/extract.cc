#include "runtime/extract.h"

#include <osg/Geode>
#include <osg/Geometry>
#include <osg/Texture2D>
#include <osgDB/Registry>
#include <osgDB/WriteFile>

#include <cmath>
#include <map>

#include "runtime/tile_io.h"

namespace r3dm {

namespace fs = std::filesystem;

Result<ExtractResult> extract(const Dataset& ds, const std::vector<TileKey>& leaves, const fs::path& out) {
  if (leaves.empty()) return Status::error("nothing to extract: the area holds no finest-level tile");
  const std::string ext = out.extension().string();
  if (ext != ".osgt" && ext != ".osgb" && ext != ".flt" && ext != ".obj")
    return Status::error(out.string() + ": extract writes .osgt, .osgb, .flt or .obj");
  const TileGrid& g = ds.info.grid;
  double cx = 0, cy = 0;
  for (const TileKey& k : leaves) cx += g.center_x(k), cy += g.center_y(k);
  cx /= double(leaves.size()), cy /= double(leaves.size());
  const TileKey mid = g.key_at(g.leaf_level, cx, cy);
  ExtractResult r;
  r.origin = {g.min_x(mid), g.min_y(mid), 0.0};
  osg::ref_ptr<osg::Group> root = new osg::Group;
  root->setName("r3dm-extract");
  std::string tiles = "tiles";
  std::map<TileKey, osg::ref_ptr<osg::Node>> files;
  for (const TileKey& k : leaves) {
    const TileKey f = k.parent();
    if (!files.count(f)) {
      auto n = read_node(ds.file(f));
      if (!n.ok()) return n.status();
      files[f] = *n;
    }
    auto ts = find_transforms(files[f].get());
    auto it = ts.find(k.name());
    if (it == ts.end()) return Status::error(ds.info.file_path(f) + ": no transform " + k.name());
    auto m = read_tile_mesh(*it->second);
    if (!m.ok()) return m.status();
    osg::ref_ptr<osg::Geometry> geom = new osg::Geometry;
    geom->setName(k.name());
    auto* v = new osg::Vec3Array(unsigned(m->vertex_count()));
    for (size_t i = 0; i < m->vertex_count(); ++i)
      (*v)[i].set(float(m->anchor[0] - r.origin[0] + m->xyz[3 * i]), float(m->anchor[1] - r.origin[1] + m->xyz[3 * i + 1]),
                  float(m->anchor[2] - r.origin[2] + m->xyz[3 * i + 2]));
    geom->setVertexArray(v);
    if (!m->uv.empty()) {
      auto* uv = new osg::Vec2Array(unsigned(m->vertex_count()));
      for (size_t i = 0; i < m->vertex_count(); ++i) (*uv)[i].set(m->uv[2 * i], m->uv[2 * i + 1]);
      geom->setTexCoordArray(0, uv, osg::Array::BIND_PER_VERTEX);
    }
    geom->addPrimitiveSet(new osg::DrawElementsUInt(GL_TRIANGLES, m->indices.begin(), m->indices.end()));
    // The ortho texture comes along, so the modeller sees what the terrain shows.
    osg::Geode* src_geode = it->second->getChild(0)->asGeode();
    for (unsigned i = 0; i < src_geode->getNumDrawables(); ++i)
      if (src_geode->getDrawable(i)->getName() == kTerrainGeometryName && src_geode->getDrawable(i)->getStateSet()) {
        osg::StateSet* ss = src_geode->getDrawable(i)->getStateSet();
        geom->setStateSet(ss);
        // Formats that reference textures by file get them written beside the extract.
        if (ext == ".obj" || ext == ".flt")
          if (auto* tex = dynamic_cast<osg::Texture2D*>(ss->getTextureAttribute(0, osg::StateAttribute::TEXTURE)))
            if (osg::Image* img = tex->getImage()) {
              const std::string name = k.name() + ".png";
              img->setFileName(name);
              osgDB::writeImageFile(*img, (out.parent_path() / name).string());
            }
      }
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->setName(k.name());
    geode->addDrawable(geom.get());
    osg::ref_ptr<osg::Group> group = new osg::Group;
    group->setName(k.name());
    group->addChild(geode.get());
    root->addChild(group.get());
    tiles += " " + k.name();
    ++r.tiles;
    r.triangles += m->indices.size() / 3;
  }
  char o[160];
  std::snprintf(o, sizeof o, "origin %.3f %.3f %.3f", r.origin[0], r.origin[1], r.origin[2]);
  root->addDescription("r3dm-extract 1");
  root->addDescription(o);
  root->addDescription(tiles);
  std::error_code ec;
  if (out.has_parent_path()) fs::create_directories(out.parent_path(), ec);
  osg::ref_ptr<osgDB::Options> opt = new osgDB::Options(ext == ".osgt" || ext == ".osgb" ? "WriteImageHint=IncludeData" : "");
  if (!osgDB::writeNodeFile(*root, out.string(), opt.get()))
    return Status::error(out.string() + ": osgDB could not write it (is the plugin for " + ext + " installed?)");
  return r;
}

}  // namespace r3dm
