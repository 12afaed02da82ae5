#pragma once
// How coarser levels follow an edit that is not evaluated directly on them: the change of the
// finest surface, sampled at a coarse vertex's (x, y).
//  - raycast: edited minus original finest surface at (x, y), by point location in each
//    finest TIN (a 2-D bucket grid, see TinLocator) - the seed's "line intersection"; where no
//    finest tile holds (x, y), as nearest;
//  - nearest: the change at the nearest finest vertex (nanoflann kd-tree) - the seed's
//    nearest-neighbour method;
//  - linear: the same by brute force, kept only as the benchmark baseline.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "runtime/edit_enums.h"
#include "runtime/kernels/boundary_insert.h"
#include "runtime/kernels/tin_locator.h"

namespace r3dm {

class DeltaField {
 public:
  DeltaField();
  ~DeltaField();
  // One finest tile before and after the edit (world coordinates). Tiles are keyed by their
  // square index so that raycast finds the one containing a point.
  void add_tile(int64_t tx, int64_t ty, const WorldMesh& before, const WorldMesh& after);
  // Call once after the last add_tile, before sampling (builds the kd-tree).
  void finish(double tile_size, double origin_x, double origin_y);

  double raycast(double x, double y) const;
  double nearest(double x, double y) const;
  double linear(double x, double y) const;
  // By propagation: raycast, nearest or linear (kDirect samples nothing: 0).
  double sample(Propagation how, double x, double y) const;

 private:
  struct Tile;
  struct Cloud;
  std::map<std::pair<int64_t, int64_t>, std::unique_ptr<Tile>> tiles_;
  std::unique_ptr<Cloud> cloud_;
  double size_ = 64, ox_ = 0, oy_ = 0;
};

}  // namespace r3dm
