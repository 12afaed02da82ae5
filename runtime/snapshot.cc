#include "runtime/snapshot.h"

#include <cmath>
#include <osg/Geometry>
#include <osg/MatrixTransform>
#include <osg/NodeVisitor>

#include "runtime/dataset.h"
#include "runtime/fsutil.h"
#include "runtime/picture.h"
#include "runtime/tile_io.h"

namespace r3dm {

namespace fs = std::filesystem;

namespace {

// Every Geometry with the product of the transforms above it (from the visited node down).
class TriangleCollector : public osg::NodeVisitor {
 public:
  TriangleCollector(std::vector<double>& xyz, std::vector<uint32_t>& tri)
      : osg::NodeVisitor(TRAVERSE_ALL_CHILDREN), xyz_(xyz), tri_(tri) {}
  void apply(osg::Transform& t) override {
    const osg::Matrixd saved = m_;
    osg::Matrixd local;
    t.computeLocalToWorldMatrix(local, this);
    m_ = local * m_;
    traverse(t);
    m_ = saved;
  }
  void apply(osg::Geometry& g) override {
    const auto* v = dynamic_cast<const osg::Vec3Array*>(g.getVertexArray());
    if (!v) return;
    const uint32_t base = uint32_t(xyz_.size() / 3);
    for (const osg::Vec3& p : *v) {
      const osg::Vec3d w = osg::Vec3d(p) * m_;
      xyz_.insert(xyz_.end(), {w.x(), w.y(), w.z()});
    }
    for (uint32_t i : triangle_indices(g))
      if (i < v->size()) tri_.push_back(base + i);
  }

 private:
  std::vector<double>& xyz_;
  std::vector<uint32_t>& tri_;
  osg::Matrixd m_;
};

}  // namespace

void collect_triangles(osg::Node& node, std::vector<double>& xyz, std::vector<uint32_t>& tri) {
  TriangleCollector c(xyz, tri);
  node.accept(c);
}

Status snapshot(const fs::path& dir, const SnapshotOptions& o, const fs::path& out) {
  if (auto f = image_format(out); !f.ok()) return f.status();  // before any work
  if (const fs::path d = dataset_around(out); !d.empty())
    return Status::input_error(out.string() + ": inside the dataset " + d.string() +
                               "; write pictures outside every dataset");
  auto ds = Dataset::open(dir);
  if (!ds.ok()) return ds.status();
  const DatasetInfo& info = ds->info;
  const int L = o.level < 0 ? info.grid.leaf_level : o.level;
  if (L < info.root_level || L > info.grid.leaf_level)
    return Status::error("level out of the dataset's range");
  std::array<double, 4> b = o.bbox;
  if (b == std::array<double, 4>{0, 0, 0, 0})
    b = {info.extent.min[0], info.extent.min[1], info.extent.max[0], info.extent.max[1]};
  auto raster = HeightRaster::over(b, o.pixel);
  if (!raster.ok()) return raster.status();
  // Every transform of the level that overlaps the area: terrain and models alike.
  const TileKey a = info.grid.key_at(L, b[0], b[1]), c = info.grid.key_at(L, b[2], b[3]);
  for (int64_t ty = a.y; ty <= c.y; ++ty)
    for (int64_t tx = a.x; tx <= c.x; ++tx) {
      const TileKey k{L, tx, ty};
      auto n = read_node(ds->file(info.file_key(k)));
      if (!n.ok()) continue;
      auto ts = find_transforms(n->get());
      auto it = ts.find(k.name());
      if (it == ts.end()) continue;
      std::vector<double> xyz;
      std::vector<uint32_t> tri;
      collect_triangles(*it->second, xyz, tri);
      rasterize(*raster, xyz, tri);
    }
  const std::array<double, 2> zr =
      o.zrange ? *o.zrange : std::array<double, 2>{info.extent.min[2], info.extent.max[2]};
  return write_picture(out, hillshade(*raster, zr[0], zr[1], o.z_exaggeration), *raster, info.hcs);
}

}  // namespace r3dm
