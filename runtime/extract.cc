#include "runtime/extract.h"

#include <unistd.h>

#include <cmath>
#include <map>
#include <osg/Geode>
#include <osg/Geometry>
#include <osg/Texture2D>
#include <osgDB/Registry>
#include <osgDB/WriteFile>
#include <vector>

#include "runtime/fsutil.h"
#include "runtime/safe_write.h"
#include "runtime/tile_io.h"

namespace r3dm {

namespace fs = std::filesystem;

namespace {

// Formats whose plugins write side files (OBJ's .mtl, OpenFlight's texture .attr, and the
// textures themselves) are written into a fresh folder beside `out`, with that folder as the
// working folder (the OpenFlight plugin writes .attr files relative to it), then every file is
// renamed into out's folder: nothing lands in the caller's working folder, nothing existing
// is written into. Single-threaded: the working folder is the process's.
Status write_with_side_files(osg::Node& root, const std::vector<osg::ref_ptr<osg::Image>>& textures,
                             const fs::path& out) {
  std::error_code ec;
  const fs::path dir = fs::absolute(out).parent_path();
  fs::create_directories(dir, ec);
  const fs::path tmp = dir / (".r3dm-extract-" + std::to_string(::getpid()));
  fs::remove_all(tmp, ec);
  if (!fs::create_directory(tmp, ec))
    return Status::error(tmp.string() + ": cannot create: " + ec.message());
  const fs::path cwd = fs::current_path(ec);
  fs::current_path(tmp, ec);
  bool ok = !ec;
  for (const auto& img : textures) ok = ok && osgDB::writeImageFile(*img, img->getFileName());
  ok = ok && osgDB::writeNodeFile(root, out.filename().string());
  fs::current_path(cwd, ec);
  Status status;
  if (!ok)
    status = Status::error(out.string() + ": osgDB could not write it (is the plugin for " +
                           out.extension().string() + " installed?)");
  for (auto it = fs::directory_iterator(tmp, ec);
       status.ok() && !ec && it != fs::directory_iterator(); it.increment(ec))
    status = rename_path(it->path(), dir / it->path().filename());
  fs::remove_all(tmp, ec);
  return status;
}

}  // namespace

Result<ExtractResult> extract(const Dataset& ds, const std::vector<TileKey>& leaves,
                              const fs::path& out) {
  if (const fs::path d = dataset_around(out); !d.empty())
    return Status::input_error(
        out.string() + ": inside the dataset " + d.string() +
        "; write extracts outside every dataset (its files may be hard links into a source)");
  if (leaves.empty())
    return Status::error("nothing to extract: the area holds no finest-level tile");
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
  std::vector<osg::ref_ptr<osg::Image>> textures;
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
      (*v)[i].set(float(m->anchor[0] - r.origin[0] + m->xyz[3 * i]),
                  float(m->anchor[1] - r.origin[1] + m->xyz[3 * i + 1]),
                  float(m->anchor[2] - r.origin[2] + m->xyz[3 * i + 2]));
    geom->setVertexArray(v);
    if (!m->uv.empty()) {
      auto* uv = new osg::Vec2Array(unsigned(m->vertex_count()));
      for (size_t i = 0; i < m->vertex_count(); ++i) (*uv)[i].set(m->uv[2 * i], m->uv[2 * i + 1]);
      geom->setTexCoordArray(0, uv, osg::Array::BIND_PER_VERTEX);
    }
    geom->addPrimitiveSet(
        new osg::DrawElementsUInt(GL_TRIANGLES, m->indices.begin(), m->indices.end()));
    // The ortho texture comes along, so the modeller sees what the terrain shows.
    osg::Geode* src_geode = it->second->getChild(0)->asGeode();
    for (unsigned i = 0; i < src_geode->getNumDrawables(); ++i)
      if (src_geode->getDrawable(i)->getName() == kTerrainGeometryName &&
          src_geode->getDrawable(i)->getStateSet()) {
        osg::StateSet* ss = src_geode->getDrawable(i)->getStateSet();
        geom->setStateSet(ss);
        // Formats that reference textures by file get them written beside the extract (by
        // write_with_side_files, which writes them from the image's own name).
        if (ext == ".obj" || ext == ".flt")
          if (auto* tex = dynamic_cast<osg::Texture2D*>(
                  ss->getTextureAttribute(0, osg::StateAttribute::TEXTURE)))
            if (osg::Image* img = tex->getImage()) {
              img->setFileName(k.name() + ".png");
              textures.push_back(img);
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
  if (ext == ".osgt" || ext == ".osgb") {  // one file, textures embedded, floats exact
    std::error_code ec;
    if (out.has_parent_path()) fs::create_directories(out.parent_path(), ec);
    if (Status s = write_node(*root, out); !s.ok()) return s;
  } else if (Status s = write_with_side_files(*root, textures, out); !s.ok()) {
    return s;
  }
  return r;
}

}  // namespace r3dm
