#include "runtime/root_file.h"

#include <cfloat>
#include <cmath>
#include <cstdlib>
#include <osg/Group>
#include <osg/PagedLOD>

#include "runtime/tile_io.h"

namespace r3dm {

Status write_root_file(const std::filesystem::path& dataset_dir, const DatasetInfo& info) {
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
    plod->setRadius(float(0.5 * std::sqrt(2 * s * s + dz * dz)));
    plod->setFileName(0, info.file_path(k));
    plod->setRange(0, 0.0f, FLT_MAX);
    root->addChild(plod.get());
  }
  return write_node(*root, dataset_dir / kRootFileName);  // a new file renamed into place
}

}  // namespace r3dm
