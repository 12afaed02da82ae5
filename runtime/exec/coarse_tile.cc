// A coarse tile's edits, within the level's own error budget (issue 13). A coarse TIN stands for
// its level's sample spacing s and was built within tin_error x s of its samples, so an edit's
// outline is followed there only as far as that bound needs:
//  1. each ring is simplified to s / 2 (a ring smaller than s adds nothing: level_outline, made
//     once per edit and level when the edit is prepared);
//  2. the edits are applied to the tile's own vertices (the trial), and separately to a probe
//     mesh that also has vertices at the simplified rings' corners and at points every s along
//     each simplified edge, s / 2 inside it: the probe's heights there are exactly what the edits
//     ask for;
//  3. a corner where the trial's surface misses the probe's by more than the bound becomes a
//     vertex, an edge along which it does is inserted as a constraint (insert_boundaries: split
//     at its crossings), and the edits are applied again. Corners and edges the bound does not
//     need add nothing, which is what made coarse levels heavier than the source.
// Everything depends only on the tile's mesh and its edits, in plan order: deterministic.
#include <algorithm>
#include <cmath>
#include <optional>

#include "runtime/exec/executor_state.h"
#include "runtime/kernels/point_insert.h"
#include "runtime/kernels/tin_locator.h"
#include "runtime/ops/height_edit.h"

namespace r3dm::exec {
namespace {

using P2 = std::array<double, 2>;

// Points every `spacing` along each edge, moved `spacing` / 2 to its left (the polygon's inside:
// outer rings run counter-clockwise, holes clockwise), with the edge's index: where the level's
// surface should already be the edit's, one half sample from its edge.
void edge_samples(const Segments& edges, double spacing, std::vector<P2>& pts,
                  std::vector<size_t>& edge_of) {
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
      edge_of.push_back(i);
    }
  }
}

// The part of segment s inside box `b` (Liang-Barsky), or nothing. An edge the bound needs is
// kept off the tile's border this way: whether a neighbour needs it too is its own decision,
// and a border split on one side only would crack the tiles apart.
std::optional<Segment2> clip(const Segment2& s, const std::array<double, 4>& b) {
  double t0 = 0, t1 = 1;
  const double dx = s[1][0] - s[0][0], dy = s[1][1] - s[0][1];
  const double p[4] = {-dx, dx, -dy, dy};
  const double q[4] = {s[0][0] - b[0], b[2] - s[0][0], s[0][1] - b[1], b[3] - s[0][1]};
  for (int k = 0; k < 4; ++k) {
    if (p[k] == 0) {
      if (q[k] < 0) return std::nullopt;
      continue;
    }
    const double r = q[k] / p[k];
    if (p[k] < 0)
      t0 = std::max(t0, r);
    else
      t1 = std::min(t1, r);
  }
  if (!(t0 < t1)) return std::nullopt;
  return Segment2{P2{s[0][0] + t0 * dx, s[0][1] + t0 * dy},
                  P2{s[0][0] + t1 * dx, s[0][1] + t1 * dy}};
}

}  // namespace

void Executor::edit_coarse_tile(const PlanTile& t, TileWork& w) {
  const double spacing = plan.info.sample_spacing(t.key.level);
  const double bound = plan.info.tin_error * spacing;
  const auto box = tile_box(t.key, 1e-9);
  LevelOutline all;
  std::vector<const Segments*> own;  // the edits' exact boundaries: never inserted here
  for (size_t e : t.edits)
    if (auto h = heights.find(e); h != heights.end()) {
      own.push_back(&h->second.coarse);
      auto o = h->second.outlines.find(t.key.level);  // none for a patch's region
      if (o == h->second.outlines.end()) continue;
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
  TileWork probe = w;              // the tile as read
  const WorldMesh plain = w.mesh;  // the same, for step 3
  apply(w);                        // the trial: the edits on the level's own vertices
  std::vector<P2> samples;
  std::vector<size_t> edge_of;
  edge_samples(all.edges, spacing, samples, edge_of);
  std::vector<P2> probe_pts = all.corners;
  probe_pts.insert(probe_pts.end(), samples.begin(), samples.end());
  insert_level_points(probe, probe_pts, box);
  apply(probe);
  const MeshSurface trial_at(w.mesh), probe_at(probe.mesh);
  auto misses = [&](const P2& p) {
    const auto zt = trial_at.height(p[0], p[1]), zp = probe_at.height(p[0], p[1]);
    return zt && zp && std::fabs(*zt - *zp) > bound;
  };
  // A corner becomes a vertex only where the trial misses the edit there by more than the bound.
  std::vector<P2> corners;
  for (const P2& c : all.corners)
    if (misses(c)) corners.push_back(c);
  Segments needed;
  size_t last = all.edges.size();  // the edge last found needed: its other samples are skipped
  for (size_t i = 0; i < samples.size(); ++i) {
    if (edge_of[i] == last) continue;
    if (misses(samples[i])) needed.push_back(all.edges[edge_of[i]]), last = edge_of[i];
  }
  // Off the border by 1 % of the spacing (and the border band), so that neighbours agree.
  const double off = std::max(0.01 * spacing, 1e-3);
  const std::array<double, 4> inner{box[0] + off, box[1] + off, box[2] - off, box[3] - off};
  Segments clipped;
  for (const Segment2& e : needed)
    if (auto c = clip(e, inner)) clipped.push_back(*c);
  needed.swap(clipped);
  if (needed.empty() && corners.empty()) return;
  w.mesh = plain;  // (apply() sets everything else the trial changed in w)
  w.touch.clear();
  insert_level_points(w, corners, box);
  if (!needed.empty()) insert_edit_boundaries(w, {&needed}, box);
  apply(w);
}

}  // namespace r3dm::exec
