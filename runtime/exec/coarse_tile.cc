// A coarse tile's edits, within the level's own error budget (issue 13). A coarse TIN stands for
// its level's sample spacing s and was built within tin_error x s of its samples, so an edit's
// outline is followed there only as far as that bound needs:
//  1. each ring is simplified to s / 2 (a ring smaller than s adds nothing: level_outline, made
//     once per edit and level when the edit is prepared);
//  2. the edits are applied to the tile's own vertices (the trial), and separately to probe
//     points at the simplified rings' corners, every s along each simplified edge, s / 2
//     inside it, and at the level's sample grid inside the footprint, each starting at the
//     tile's surface there: their heights are exactly what the edits ask for;
//  3. where the trial's surface misses the probe's by more than the bound, that corner or point
//     becomes a vertex (with Delaunay flips around it where they move the surface by at most a
//     quarter of the bound, point_insert.h) and the edits are applied again, until none misses
//     (a few rounds).
// Nothing else is inserted: an outline inserted as constraints added a vertex at every crossing
// of the coarse TIN, which is what made coarse levels heavier than the source.
// Everything depends only on the tile's mesh and its edits, in plan order: deterministic.
#include <algorithm>
#include <cmath>

#include "runtime/exec/executor_state.h"
#include "runtime/kernels/point_insert.h"
#include "runtime/kernels/tin_locator.h"
#include "runtime/ops/height_edit.h"

namespace r3dm::exec {
namespace {

using P2 = std::array<double, 2>;

// Points every `spacing` along each edge, moved `spacing` / 2 to its left (the polygon's inside:
// outer rings run counter-clockwise, holes clockwise): where the level's surface should already
// be the edit's, one half sample from its edge.
void edge_samples(const Segments& edges, double spacing, std::vector<P2>& pts) {
  for (size_t i = 0; i < edges.size(); ++i) {
    const P2 a = edges[i][0], b = edges[i][1];
    const double len = std::hypot(b[0] - a[0], b[1] - a[1]);
    if (!(len > 0)) continue;
    const double nx = -(b[1] - a[1]) / len * 0.5 * spacing,
                 ny = (b[0] - a[0]) / len * 0.5 * spacing;
    // At most 4096 a edge: an edge longer than that many samples is far beyond a tile anyway.
    const int n = int(std::clamp(std::ceil(len / spacing), 1.0, 4096.0));
    for (int j = 1; j <= n; ++j) {
      const double s = double(j) / double(n + 1);
      pts.push_back({a[0] + s * (b[0] - a[0]) + nx, a[1] + s * (b[1] - a[1]) + ny});
    }
  }
}

// Where in its cell an inside sample lies: off the centre, so that no sample is equidistant from
// the finer levels' grid vertices (propagation by the nearest finest vertex would then depend on
// how a tie is broken).
constexpr double kPhase = 0.5 + 0.0917;

// Points of the level's sample grid inside the edit's footprint and the tile: where the level's
// surface should be the edit's away from its edge. At most about kMaxInside of them: where the
// footprint holds more cells of the grid (a dataset.xml may declare up to 65536 cells a side),
// every k-th cell each way, so that no input makes a tile's probe unbounded.
constexpr double kMaxInside = 16384;
void inside_samples(const HeightOp& op, double spacing, const std::array<double, 4>& tile,
                    std::vector<P2>& pts) {
  const std::array<double, 4> b = op.bounds();
  const double x0 = std::max(b[0], tile[0]), y0 = std::max(b[1], tile[1]);
  const double x1 = std::min(b[2], tile[2]), y1 = std::min(b[3], tile[3]);
  if (!(x0 < x1 && y0 < y1 && spacing > 0)) return;
  const double i0 = std::floor(x0 / spacing), j0 = std::floor(y0 / spacing);
  const double ni = std::ceil(x1 / spacing) - i0, nj = std::ceil(y1 / spacing) - j0;
  if (!(ni * nj < 1e12)) return;  // (NaN, or far beyond any tile)
  const double k = std::max(1.0, std::ceil(std::sqrt(ni * nj / kMaxInside)));
  for (double i = 0; i < ni; i += k)
    for (double j = 0; j < nj; j += k) {
      const P2 p{(i0 + i + kPhase) * spacing, (j0 + j + kPhase) * spacing};
      if (p[0] > x0 && p[0] < x1 && p[1] > y0 && p[1] < y1 && op.weight(p[0], p[1]) >= 1)
        pts.push_back(p);
    }
}

// How far a Delaunay flip around an inserted point may move the level's surface as read, as a
// share of the level's bound (the thinning after the edits takes half of it).
constexpr double kFlipShare = 0.25;

// Rounds of points added where the level misses the edit (a point rarely pushes a neighbour out
// of the bound, and two rounds rarely in a row).
constexpr int kRounds = 3;

}  // namespace

void Executor::edit_coarse_tile(const PlanTile& t, TileWork& w) {
  const double spacing = plan.info.sample_spacing(t.key.level);
  const double bound = plan.info.tin_error * spacing;
  const auto box = tile_box(t.key, 1e-9);
  LevelOutline all;
  std::vector<const Segments*> own;       // the edits' exact boundaries: never inserted here
  std::vector<const HeightOp*> outlined;  // the edits whose outline this level follows
  for (size_t e : t.edits)
    if (auto h = heights.find(e); h != heights.end()) {
      own.push_back(&h->second.coarse);
      auto o = h->second.outlines.find(t.key.level);  // none for a patch's region
      if (o == h->second.outlines.end() || o->second.corners.empty()) continue;
      outlined.push_back(&h->second.op);
      all.corners.insert(all.corners.end(), o->second.corners.begin(), o->second.corners.end());
      all.edges.insert(all.edges.end(), o->second.edges.begin(), o->second.edges.end());
    }
  auto apply = [&](TileWork& x) {
    x.inserted = own;
    for (size_t e : t.edits)
      std::visit([&](const auto& op) { ops::edit_coarse(*this, t.key, e, op, x); },
                 plan.edits[e].op);
  };
  if (all.edges.empty() && all.corners.empty()) return apply(w);
  const WorldMesh plain = w.mesh;  // the tile as read, for the rounds
  std::vector<P2> pts = all.corners;
  edge_samples(all.edges, spacing, pts);
  for (const HeightOp* op : outlined) inside_samples(*op, spacing, box, pts);
  // The probe: the points where a vertex could go (off the border band), each as a vertex of
  // no triangle at the tile's surface there; the edits then give it the height a vertex there
  // would get (they work vertex by vertex).
  TileWork probe;
  std::vector<P2> probe_pts;
  const MeshSurface before(plain);
  const double band = border_band(box);
  for (const P2& p : pts)
    if (const auto z = before.height(p[0], p[1]); z && clear_of_border(p, box, band)) {
      probe.mesh.add(p[0], p[1], *z, 0, 0);
      probe_pts.push_back(p);
    }
  apply(probe);
  apply(w);  // the trial: the edits on the level's own vertices
  // Where the trial misses the edit by more than the bound, the probe's point becomes a vertex;
  // the edits are applied again to the tile as read with all the points so far, and the points
  // not yet in are checked again (a new vertex reshapes its neighbours' triangles), a few rounds.
  std::vector<P2> added;
  std::vector<uint8_t> in(probe_pts.size(), 0);
  for (int round = 0; round < kRounds; ++round) {
    const MeshSurface trial_at(w.mesh);
    size_t found = 0;
    for (size_t i = 0; i < probe_pts.size(); ++i) {
      if (in[i]) continue;
      const P2& p = probe_pts[i];
      const auto zt = trial_at.height(p[0], p[1]);
      if (zt && std::fabs(*zt - probe.mesh.z[i]) > bound) in[i] = 1, added.push_back(p), ++found;
    }
    if (found == 0) return;
    w.mesh = plain;  // (apply() sets everything else the trial changed in w)
    w.touch.clear();
    insert_level_points(w, added, box, kFlipShare * bound);
    // Each new vertex starts at the tile's surface as read, as its probe point did (a flip
    // around an earlier point may have reshaped the triangle it was interpolated from).
    for (size_t v = plain.size(); v < w.mesh.size(); ++v)
      if (const auto z = before.height(w.mesh.x[v], w.mesh.y[v])) w.mesh.z[v] = *z;
    apply(w);
  }
}

}  // namespace r3dm::exec
