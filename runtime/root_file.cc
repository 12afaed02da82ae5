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
    double holds = square;
    // (Only a subtree reaching past the square or the extent's heights by more than a
    // millimetre grows it: a dataset without models keeps its root.osgb bit for bit.)
    constexpr double kPast = 1e-3;
    auto past = [&](const std::array<double, 6>& e) {
      return e[0] < info.grid.min_x(k) - kPast || e[1] < info.grid.min_y(k) - kPast ||
             e[3] > info.grid.max_x(k) + kPast || e[4] > info.grid.max_y(k) + kPast ||
             e[2] < zlo - kPast || e[5] > zhi + kPast;
    };
    if (auto e = subtrees.find(k); e != subtrees.end() && e->second[0] <= e->second[3] &&
                                   e->second[1] <= e->second[4] && past(e->second)) {
      const osg::Vec3d c = plod->getCenter();  // (as stored)
      std::array<double, 6> box = e->second;
      box[2] = std::min(box[2], zlo), box[5] = std::max(box[5], zhi);
      holds = std::max(holds, farthest_corner({c.x(), c.y(), c.z()}, box));
    }
    plod->setRadius(holds > square ? float_at_least(holds) : float(square));
    plod->setFileName(0, info.file_path(k));
    plod->setRange(0, 0.0f, FLT_MAX);
    root->addChild(plod.get());
  }
  return write_node(*root, dataset_dir / kRootFileName);  // a new file renamed into place
}

}  // namespace r3dm
