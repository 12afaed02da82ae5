#include "runtime/root_file.h"

#include <cfloat>
#include <cmath>
#include <osg/Group>
#include <osg/PagedLOD>

#include "runtime/tile_io.h"

namespace r3dm {

Status write_root_file(const std::filesystem::path& dataset_dir, const DatasetInfo& info) {
  if (info.roots.empty())
    return Status::error(dataset_dir.string() + ": the dataset has no root tiles");
  osg::ref_ptr<osg::Group> root = new osg::Group;
  root->setName("root");
  const double zmid = 0.5 * (info.extent.min[2] + info.extent.max[2]);
  const double dz = info.extent.max[2] - info.extent.min[2];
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
  // A previous root.osgb may be a hard link into a source dataset (build links untouched files
  // into its staging folder): unlink it rather than write through it.
  std::error_code ec;
  std::filesystem::remove(dataset_dir / kRootFileName, ec);
  return write_node(*root, dataset_dir / kRootFileName);
}

}  // namespace r3dm
