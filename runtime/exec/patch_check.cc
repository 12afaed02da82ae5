// A sculpted tile is the user's mesh: before anything is published it must still be a TIN over
// the ground its source tile covered (a vertex dragged across its neighbours folds triangles,
// deleted triangles leave holes a viewer sees through).
#include <cmath>
#include <cstdio>

#include "runtime/exec/executor_state.h"
#include "runtime/kernels/tin_check.h"
#include "runtime/kernels/tin_locator.h"

namespace r3dm::exec {

namespace {

// Within this distance of the tile's square a patch that moved border vertices (as the tile
// across did too, check_patched_borders) may uncover its own source's ground: the tile across
// covers it now.
constexpr double kMovedBorderBand = 2.0;

std::string at(double x, double y) {
  char b[64];
  std::snprintf(b, sizeof b, "(%.2f, %.2f)", x, y);
  return b;
}

}  // namespace

Status Executor::check_patched_tins() const {
  for (const TileKey& k : patched) {
    const TileWork& w = leaves.at(k);
    const WorldMesh& m = w.mesh;
    const std::array<double, 3>& a = w.original.anchor;
    std::vector<float> xyz(3 * m.size());
    for (size_t v = 0; v < m.size(); ++v)
      xyz[3 * v] = float(m.x[v] - a[0]), xyz[3 * v + 1] = float(m.y[v] - a[1]),
              xyz[3 * v + 2] = float(m.z[v] - a[2]);
    std::vector<uint32_t> tri = m.tri;
    const std::string where = "the sculpted terrain of " + k.name();
    if (auto p = tin_problem(xyz, tri))
      return Status::input_error(where + " is not a TIN: " + *p +
                                 "; a vertex moved across its neighbours folds the surface "
                                 "(move vertices up and down, or fix it in the modelling tool)");
    // Every triangle of the source tile still has ground under its centroid.
    const auto sq = tile_box(k, 0);
    const WorldMesh was = load_work(w.original).mesh;
    const bool borders_moved = border_set(m, sq) != border_set(was, sq);
    const MeshSurface now(m);
    for (size_t t = 0; t + 2 < was.tri.size(); t += 3) {
      double cx = 0, cy = 0;
      for (size_t c = 0; c < 3; ++c)
        cx += was.x[was.tri[t + c]] / 3, cy += was.y[was.tri[t + c]] / 3;
      if (borders_moved && !(cx > sq[0] + kMovedBorderBand && cx < sq[2] - kMovedBorderBand &&
                             cy > sq[1] + kMovedBorderBand && cy < sq[3] - kMovedBorderBand))
        continue;
      if (!now.height(cx, cy))
        return Status::input_error(where + " has a hole at " + at(cx, cy) +
                                   ": no triangle covers ground the tile covered (triangles "
                                   "deleted in the modelling tool?); the tile must cover its "
                                   "square as the extracted one did");
    }
  }
  return {};
}

}  // namespace r3dm::exec
