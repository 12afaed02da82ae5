#include "runtime/kernels/propagate.h"

#include <cmath>
#include <nanoflann.hpp>

namespace r3dm {

struct DeltaField::Tile {
  Tile(const WorldMesh& b, const WorldMesh& a) : before(b), after(a) {}
  MeshSurface before, after;
};

struct DeltaField::Cloud {
  std::vector<double> x, y, d;  // finest vertices (after the edit) and their change
  size_t kdtree_get_point_count() const { return x.size(); }
  double kdtree_get_pt(size_t i, size_t dim) const { return dim == 0 ? x[i] : y[i]; }
  template <class B>
  bool kdtree_get_bbox(B&) const {
    return false;
  }
  using Tree =
      nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Cloud>, Cloud, 2>;
  std::unique_ptr<Tree> tree;
};

DeltaField::DeltaField() : cloud_(std::make_unique<Cloud>()) {}
DeltaField::~DeltaField() = default;

void DeltaField::add_tile(int64_t tx, int64_t ty, const WorldMesh& before, const WorldMesh& after) {
  auto t = std::make_unique<Tile>(before, after);
  for (size_t i = 0; i < after.size(); ++i) {
    const auto zb = t->before.height(after.x[i], after.y[i]);
    cloud_->x.push_back(after.x[i]);
    cloud_->y.push_back(after.y[i]);
    cloud_->d.push_back(zb ? after.z[i] - *zb : 0.0);
  }
  tiles_[{tx, ty}] = std::move(t);
}

void DeltaField::finish(double tile_size, double origin_x, double origin_y) {
  size_ = tile_size, ox_ = origin_x, oy_ = origin_y;
  cloud_->tree =
      std::make_unique<Cloud::Tree>(2, *cloud_, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  cloud_->tree->buildIndex();
}

double DeltaField::raycast(double x, double y) const {
  const int64_t tx = int64_t(std::floor((x - ox_) / size_)),
                ty = int64_t(std::floor((y - oy_) / size_));
  // A point on a tile border belongs to the east / north tile; try the neighbours when that
  // tile is not part of the edit.
  for (int64_t dy = 0; dy >= -1; --dy)
    for (int64_t dx = 0; dx >= -1; --dx) {
      auto it = tiles_.find({tx + dx, ty + dy});
      if (it == tiles_.end()) continue;
      const auto zb = it->second->before.height(x, y), za = it->second->after.height(x, y);
      if (zb && za) return *za - *zb;
    }
  // No finest tile under the point (a nodata hole, the dataset's edge): the change of the
  // nearest finest vertex, not none (an unmoved coarse vertex there dragged its triangles into
  // ground the edit moved by metres).
  return nearest(x, y);
}

double DeltaField::nearest(double x, double y) const {
  if (cloud_->x.empty()) return 0.0;
  const double q[2] = {x, y};
  size_t idx = 0;
  double d2 = 0;
  nanoflann::KNNResultSet<double> rs(1);
  rs.init(&idx, &d2);
  cloud_->tree->findNeighbors(rs, q, nanoflann::SearchParams());
  return cloud_->d[idx];
}

double DeltaField::linear(double x, double y) const {
  double best = 1e300, d = 0.0;
  for (size_t i = 0; i < cloud_->x.size(); ++i) {
    const double e =
        (cloud_->x[i] - x) * (cloud_->x[i] - x) + (cloud_->y[i] - y) * (cloud_->y[i] - y);
    if (e < best) best = e, d = cloud_->d[i];
  }
  return d;
}

double DeltaField::sample(Propagation how, double x, double y) const {
  switch (how) {
    case Propagation::kDirect:
      return 0;
    case Propagation::kRaycast:
      return raycast(x, y);
    case Propagation::kNearest:
      return nearest(x, y);
    case Propagation::kLinear:
      return linear(x, y);
  }
  return 0;
}

}  // namespace r3dm
