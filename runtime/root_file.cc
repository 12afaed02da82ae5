#include "runtime/root_file.h"

#include <cfloat>
#include <cmath>
#include <cstdlib>
#include <osg/Group>
#include <osg/PagedLOD>

#include "runtime/bounds.h"
#include "runtime/tile_io.h"

namespace r3dm {

Status write_root_file(const std::filesystem::path& dataset_dir, const DatasetInfo& info,
                       const SubtreeExtents& subtrees) {
  if (info.roots.empty())
    return Status::error(dataset_dir.string() + ": the dataset has no root tiles");
  osg::ref_ptr<osg::Group> root = new osg::Group;
  root->setName("root");
  // The extent as dataset.xml holds it (six decimals): the same root.osgb whether the extent was
  // computed (synth) or read back and recomputed (build), so an unchanged dataset keeps its bytes.
  auto as_written = [](double v) { return std::strtod(format_fixed(v).c_str(), nullptr); };
  const double zlo = as_written(info.extent.min[2]), zhi = as_written(info.extent.max[2]);
  const double zmid = 0.5 * (zlo + zhi);
  const double dz = zhi - zlo;
  for (const TileKey& k : info.roots) {
    const double s = info.grid.tile_size(k.level);
    osg::ref_ptr<osg::PagedLOD> plod = new osg::PagedLOD;
    plod->setName(k.name());
    plod->setCenterMode(osg::LOD::USER_DEFINED_CENTER);
    plod->setCenter(osg::Vec3d(info.grid.center_x(k), info.grid.center_y(k), zmid));
    const double square = 0.5 * std::sqrt(2 * s * s + dz * dz);
    // The farthest corner of the square (the extent's heights) and of what the subtree reaches,
    // from the centre as stored (a float: a radius around the unrounded centre missed corners).
    std::array<double, 6> box{info.grid.min_x(k), info.grid.min_y(k), zlo,
                              info.grid.max_x(k), info.grid.max_y(k), zhi};
    if (auto e = subtrees.find(k);
        e != subtrees.end() && e->second[0] <= e->second[3] && e->second[1] <= e->second[4])
      for (int c = 0; c < 3; ++c)
        box[size_t(c)] = std::min(box[size_t(c)], e->second[size_t(c)]),
        box[size_t(c + 3)] = std::max(box[size_t(c + 3)], e->second[size_t(c + 3)]);
    const osg::Vec3d c = plod->getCenter();  // (as stored)
    const double holds = std::max(square, farthest_corner({c.x(), c.y(), c.z()}, box));
    // (Grown only past a millimetre: a dataset without models keeps its root.osgb bit for bit.)
    plod->setRadius(holds > square + 1e-3 ? float_at_least(holds) : float(square));
    plod->setFileName(0, info.file_path(k));
    plod->setRange(0, 0.0f, FLT_MAX);
    root->addChild(plod.get());
  }
  return write_node(*root, dataset_dir / kRootFileName);  // a new file renamed into place
}

}  // namespace r3dm
