// A coarse tile's edits, within the level's own error budget (issue 13). A coarse TIN stands for
// its level's sample spacing s and was built within tin_error x s of its samples, so an edit's
// outline is followed there only as far as that bound needs:
//  1. each ring is simplified to s / 2 (a ring smaller than s adds nothing: level_outline, made
//     once per edit and level when the edit is prepared);
//  2. the edits are applied to the tile's own vertices (the trial), and separately to probe
//     points at the simplified rings' corners (where the edit's blend is at least s wide: a
//     narrower one is a step within one sample, whose corner no surface of spacing s meets),
//     every s along each simplified edge, s / 2 inside it, and at the level's sample grid
//     inside the footprint, each starting at the tile's surface there: their heights are
//     exactly what the edits ask for;
//  3. where the trial's surface misses the probe's by more than the bound, that corner or point
//     becomes a vertex (with Delaunay flips around it where they move the surface by at most a
//     quarter of the bound, point_insert.h) and the edits are applied again, until none misses
//     (a few rounds).
// Nothing else is inserted: an outline inserted as constraints added a vertex at every crossing
// of the coarse TIN, which is what made coarse levels heavier than the source.
// Everything depends only on the tile's mesh and its edits, in plan order: deterministic.
#include <algorithm>
#include <cmath>

#include "runtime/bounds.h"
#include "runtime/exec/coarse_outline.h"
#include "runtime/exec/executor_state.h"
#include "runtime/kernels/box_grid.h"
#include "runtime/kernels/geom2.h"
#include "runtime/kernels/point_insert.h"
#include "runtime/kernels/tin_locator.h"
#include "runtime/ops/height_edit.h"

namespace r3dm::exec {
namespace {

// Points every `spacing` along each edge, moved `offset` to its left (the polygon's inside:
// outer rings run counter-clockwise, holes clockwise; a negative offset is outside), and with
// `ends` also at the edge's two ends moved so.
void edge_samples(const Segments& edges, double spacing, double offset, bool ends,
                  std::vector<P2>& pts) {
  for (size_t i = 0; i < edges.size(); ++i) {
    const P2 a = edges[i][0], b = edges[i][1];
    const double len = std::hypot(b[0] - a[0], b[1] - a[1]);
    if (!(len > 0)) continue;
    const double nx = -(b[1] - a[1]) / len * offset, ny = (b[0] - a[0]) / len * offset;
    // At most 4096 a edge: an edge longer than that many samples is far beyond a tile anyway.
    const int n = int(std::clamp(std::ceil(len / spacing), 1.0, 4096.0));
    for (int j = ends ? 0 : 1; j <= (ends ? n + 1 : n); ++j) {
      const double s = double(j) / double(n + 1);
      pts.push_back({a[0] + s * (b[0] - a[0]) + nx, a[1] + s * (b[1] - a[1]) + ny});
    }
  }
}

// Points every `spacing` around a box: the outside probe of an edit this level has no outline
// for (smaller than its samples), which still moves the vertices it holds.
void box_samples(const std::array<double, 4>& b, double spacing, std::vector<P2>& pts) {
  const P2 c[4] = {{b[0], b[1]}, {b[2], b[1]}, {b[2], b[3]}, {b[0], b[3]}};
  Segments ring;
  for (int k = 0; k < 4; ++k) ring.push_back({c[k], c[(k + 1) % 4]});
  edge_samples(ring, spacing, 0, true, pts);
}

// A model's seat (FlattenOp::seats_model) as every level must meet it: the exact rings' corners
// (a simplified ring cuts the corners the model's base stands on) and points every half sample
// along their edges, on the edges (inside, for the operator).
void seat_samples(const HeightOp& op, double spacing, std::vector<P2>& pts) {
  auto ring = [&](const std::vector<P2>& r) {
    Segments edges;
    for (size_t i = 0; i < r.size(); ++i) {
      pts.push_back(r[i]);
      edges.push_back({r[i], r[(i + 1) % r.size()]});
    }
    edge_samples(edges, 0.5 * spacing, 0, false, pts);
  };
  for (size_t p = 0; p < op.outers.size(); ++p) {
    ring(op.outers[p]);
    if (p < op.holes.size())
      for (const auto& h : op.holes[p]) ring(h);
  }
}

// Where in its cell an inside sample lies: off the centre, so that no sample is equidistant from
// the finer levels' grid vertices (propagation by the nearest finest vertex would then depend on
// how a tie is broken).
constexpr double kPhase = 0.5 + 0.0917;

// Points of the level's sample grid inside the edit's footprint and the tile: where the level's
// surface should be the edit's away from its edge. `per_side` x `per_side` of them a cell: 1 for
// a flatten or a direct offset (a plane, or the level's own surface moved: between two samples
// the level is as good as the source's), 2 for an edit that follows the finest level's change
// (a sculpt, a propagated offset: curved ground, which long triangles moved at their corners
// cut through between one cell's sample and the next). At most about kMaxInside x per_side^2 of
// them: where the footprint holds more cells of the grid (a dataset.xml may declare up to 65536
// cells a side), every k-th cell each way, so that no input makes a tile's probe unbounded.
constexpr double kMaxInside = 16384;
void inside_samples(const HeightOp& op, double spacing, int per_side,
                    const std::array<double, 4>& tile, std::vector<P2>& pts) {
  const std::array<double, 4> b = op.bounds();
  const double x0 = std::max(b[0], tile[0]), y0 = std::max(b[1], tile[1]);
  const double x1 = std::min(b[2], tile[2]), y1 = std::min(b[3], tile[3]);
  if (!(x0 < x1 && y0 < y1 && spacing > 0)) return;
  const double i0 = std::floor(x0 / spacing), j0 = std::floor(y0 / spacing);
  const double ni = std::ceil(x1 / spacing) - i0, nj = std::ceil(y1 / spacing) - j0;
  if (!(ni * nj < 1e12)) return;  // (NaN, or far beyond any tile)
  const double k = std::max(1.0, std::ceil(std::sqrt(ni * nj / kMaxInside)));
  // (Within a cell: kPhase for one sample; kPhase - 0.5 and kPhase for two a side.)
  std::vector<double> at;
  for (int m = 0; m < per_side; ++m) at.push_back(kPhase - 0.5 + double(m + 1) / per_side - 0.5);
  for (double i = 0; i < ni; i += k)
    for (double j = 0; j < nj; j += k)
      for (double fx : at)
        for (double fy : at) {
          const P2 p{(i0 + i + fx) * spacing, (j0 + j + fy) * spacing};
          if (p[0] > x0 && p[0] < x1 && p[1] > y0 && p[1] < y1 && op.weight(p[0], p[1]) >= 1)
            pts.push_back(p);
        }
}

// How far a Delaunay flip around an inserted point may move the level's surface as read, as a
// share of the level's bound (the thinning after the edits takes half of it).
constexpr double kFlipShare = 0.25;

// Inside an edit that follows the finest level's change (inside_samples' two a side), the share
// of the bound a probe point may miss by: the level is then within its bound between the points
// too (curved ground between them), and after the thinning's half. (A third, by measurement: a
// 10 m mound 24 m across, subdivided finely, was 0.59 m off at level 14's grid points with half,
// bound 0.5; none over with a third.)
constexpr double kStrictShare = 0.35;

// Rounds of points added where the level misses the edit (a point rarely pushes a neighbour out
// of the bound, and two rounds rarely in a row).
constexpr int kRounds = 3;

// Where the edits stop along the edges out of the vertices they moved (by more than
// `min_move`): a point half a sample beyond, so that no triangle of a moved vertex reaches
// farther. A coarse TIN's triangles span many samples: without the cut, one pit sagged the level
// tens of metres around it, where no probe point looked. An edge whose two ends moved (two edits
// far apart, or one edit's vertices at both ends of a long edge over ground it does not reach)
// is cut from each end. `z0` holds each vertex's height before the edits, `bounds` each op's
// bounds().
void exit_points(const WorldMesh& m, const std::vector<double>& z0,
                 const std::vector<const HeightOp*>& ops,
                 const std::vector<std::array<double, 4>>& bounds, double min_move, double spacing,
                 std::vector<P2>& out, std::vector<OutlineExit>& on_outline) {
  auto moved = [&](uint32_t v) { return !(std::fabs(m.z[v] - z0[v]) <= min_move); };
  std::vector<uint64_t> edges;
  for (size_t i = 0; i + 2 < m.tri.size(); i += 3)
    for (size_t k = 0; k < 3; ++k) {
      const uint32_t a = m.tri[i + k], b = m.tri[i + (k + 1) % 3];
      if (moved(a) || moved(b)) edges.push_back(uint64_t(std::min(a, b)) << 32 | std::max(a, b));
    }
  std::sort(edges.begin(), edges.end());
  // (The edits near an edge found through a grid of their bounds over the mesh's box: a root
  // tile holds the whole city's.)
  const BoxGrid grid(bounds, mesh_box(m));
  std::vector<uint32_t> candidates;
  std::vector<std::pair<const HeightOp*, std::array<double, 4>>> near;  // (op, its bounds)
  for (size_t i = 0; i < edges.size(); ++i) {
    const uint64_t e = edges[i];
    if (i > 0 && edges[i - 1] == e) continue;
    // An edge of one triangle only: on the tile's outline (border edges: the neighbour across
    // finds the same point from the same two vertices and edits).
    const bool outline = i + 1 == edges.size() || edges[i + 1] != e;
    // Ends in position order, not index order: the tile across a border edge numbers them its
    // own way, and must compute the same cut points from the same end, bit for bit.
    uint32_t a = uint32_t(e >> 32), b = uint32_t(e);
    if (std::make_pair(m.x[b], m.y[b]) < std::make_pair(m.x[a], m.y[a])) std::swap(a, b);
    const P2 pa{m.x[a], m.y[a]}, pb{m.x[b], m.y[b]};
    const double len = std::hypot(pb[0] - pa[0], pb[1] - pa[1]);
    if (!(len > spacing)) continue;  // (a short edge ends within half a sample anyway)
    near.clear();
    grid.query({std::min(pa[0], pb[0]), std::min(pa[1], pb[1]), std::max(pa[0], pb[0]),
                std::max(pa[1], pb[1])},
               candidates);
    for (uint32_t k : candidates) {
      const std::array<double, 4>& bb = bounds[k];
      if (std::max(pa[0], pb[0]) >= bb[0] && std::min(pa[0], pb[0]) <= bb[2] &&
          std::max(pa[1], pb[1]) >= bb[1] && std::min(pa[1], pb[1]) <= bb[3])
        near.push_back({ops[k], bb});
    }
    // How far from `from` along the edge the edits reach: the first point of the walk in eighths
    // of a sample that no edit touches (or len and beyond). Points within an edit's touch_radius
    // of one it touches are not evaluated: inside a footprint or along a band, most of them.
    auto reach_from = [&](const P2& from, const P2& to) {
      const double step = spacing / 8;
      double d = 0, known = -1;  // touched up to `known` (exclusive), by a radius seen
      for (; d < len; d += step) {
        if (d < known) continue;
        const double x = from[0] + d / len * (to[0] - from[0]);
        const double y = from[1] + d / len * (to[1] - from[1]);
        double r = 0;
        for (const auto& n : near) {
          const std::array<double, 4>& bb = n.second;  // (outside its bounds: no weight)
          if (x >= bb[0] && x <= bb[2] && y >= bb[1] && y <= bb[3])
            r = std::max(r, n.first->touch_radius(x, y));
        }
        if (!(r > 0)) break;
        known = d + r;
      }
      return d;
    };
    // (An edge the edits touch all along from a gets no cut from b either: most edges inside a
    // footprint, walked once instead of twice.)
    const double ra = moved(a) ? reach_from(pa, pb) : -1;
    const double rb = moved(b) && ra < len ? reach_from(pb, pa) : -1;
    // Cut points, half a sample past the edits, as fractions of a -> b.
    double fa = ra >= 0 ? (ra + 0.5 * spacing) / len : 2;
    double fb = rb >= 0 ? 1 - (rb + 0.5 * spacing) / len : -1;
    const double margin = 0.25 * spacing / len;
    if (!(fa < 1 - margin)) fa = 2;  // (beyond the far end: no cut from a)
    if (!(fb > margin)) fb = -1;
    if (fa <= 1 && fb >= 0 && !(fb - fa > margin)) fa = 0.5 * (fa + fb), fb = -1;  // (one cut)
    for (const double f : {fa, fb}) {
      if (!(f >= 0 && f <= 1)) continue;
      const P2 p{pa[0] + f * (pb[0] - pa[0]), pa[1] + f * (pb[1] - pa[1])};
      if (outline)
        on_outline.push_back({p, a, b, f});
      else
        out.push_back(p);
    }
  }
}

// Per point from `first`: whether the edits settle it exactly, every edit whose bounds hold it
// having weight 0 or 1 there (none in its blend band), so the level must meet what they ask for
// there whatever edit's probe the point came from. A point beyond one edit's band but deep inside
// another's footprint is such a point: no probe of that footprint may lie between its inside
// samples and the band, where a long triangle to the band's far side sags.
std::vector<uint8_t> settled(const std::vector<P2>& pts, size_t first,
                             const std::vector<const HeightOp*>& ops,
                             const std::vector<std::array<double, 4>>& bounds) {
  std::vector<uint8_t> out(pts.size(), 0);
  if (first >= pts.size()) return out;
  Bounds2 box;
  for (size_t i = first; i < pts.size(); ++i) box.add(pts[i]);
  const BoxGrid grid(bounds, box.box());
  std::vector<uint32_t> near;
  for (size_t i = first; i < pts.size(); ++i) {
    const P2& p = pts[i];
    grid.query({p[0], p[1], p[0], p[1]}, near);
    bool exact = true;
    for (size_t k = 0; k < near.size() && exact; ++k) {
      const std::array<double, 4>& b = bounds[near[k]];
      if (!(p[0] >= b[0] && p[0] <= b[2] && p[1] >= b[1] && p[1] <= b[3])) continue;
      const double wt = ops[near[k]]->weight(p[0], p[1]);
      exact = wt == 0 || wt == 1;
    }
    out[i] = exact;
  }
  return out;
}

}  // namespace

void Executor::edit_coarse_tile(const PlanTile& t, TileWork& w) {
  const double spacing = plan.info.sample_spacing(t.key.level);
  const double bound = plan.info.tin_error * spacing;
  const auto box = tile_box(t.key, 1e-9);
  LevelOutline all;
  std::vector<const Segments*> own;       // the edits' exact boundaries: never inserted here
  std::vector<const HeightOp*> outlined;  // the edits whose outline this level follows
  std::vector<int> per_side;              // and their inside samples a cell side
  // Beyond each edit's blend band, half a sample out: there the level must keep its surface as
  // read, though a vertex the edit moved may span long triangles out to it.
  std::vector<P2> outside;
  std::vector<const HeightOp*> all_ops;
  std::vector<std::array<double, 4>> all_bounds;  // each op's bounds(), once per tile
  std::vector<P2> seats;  // on the outline of a model's seat, every half sample
  for (size_t e : t.edits)
    if (auto h = heights.find(e); h != heights.end()) {
      own.push_back(&h->second.coarse);
      const HeightOp& op = h->second.op;
      all_ops.push_back(&op);
      all_bounds.push_back(op.bounds());
      auto o = h->second.outlines.find(t.key.level);
      const bool has_outline = o != h->second.outlines.end() && !o->second.corners.empty();
      if (has_outline) {
        edge_samples(o->second.edges, spacing, -(op.blend + 0.5 * spacing), true, outside);
      } else if (o != h->second.outlines.end()) {  // (too small for this level)
        std::array<double, 4> b = all_bounds.back();
        b = {b[0] - 0.5 * spacing, b[1] - 0.5 * spacing, b[2] + 0.5 * spacing,
             b[3] + 0.5 * spacing};
        box_samples(b, spacing, outside);
      }
      if (!has_outline) continue;
      outlined.push_back(&op);
      per_side.push_back(reads_finest(plan.edits[e]) ? 2 : 1);
      // A blend narrower than the level's samples makes the edge a step within one sample: the
      // level follows the edit's area (edge and inside samples), not the step's corners, where
      // no surface of this spacing can meet both sides (the source level does not either).
      // (A model's seat is followed along its outline whatever its blend: the model's base
      // stands there, and would float over or sink into a level that smoothed the step.)
      if (h->second.op.blend >= spacing || h->second.seats_model)
        all.corners.insert(all.corners.end(), o->second.corners.begin(), o->second.corners.end());
      if (h->second.seats_model) seat_samples(h->second.op, spacing, seats);
      all.edges.insert(all.edges.end(), o->second.edges.begin(), o->second.edges.end());
    }
  auto apply = [&](TileWork& x) {
    x.inserted = own;
    x.buckets = std::make_shared<VertexBuckets>(x.mesh);  // (the edits move no vertex in x, y)
    for (size_t e : t.edits)
      std::visit([&](const auto& op) { ops::edit_coarse(*this, t.key, e, op, x); },
                 plan.edits[e].op);
    x.buckets.reset();
  };
  // (No early return for a tile without probe points, such as one with patch regions alone:
  // splits of its border edges must be decided as in the tile across, which may have probes.)
  const WorldMesh plain = w.mesh;  // the tile as read, for the rounds
  std::vector<P2> pts = all.corners;
  pts.insert(pts.end(), seats.begin(), seats.end());
  edge_samples(all.edges, spacing, 0.5 * spacing, false, pts);
  // Inside an edit that follows the finest change, a probe point misses at kStrictShare of the
  // bound.
  std::vector<uint8_t> strict(pts.size(), 0);
  for (size_t i = 0; i < outlined.size(); ++i) {
    inside_samples(*outlined[i], spacing, per_side[i], box, pts);
    strict.resize(pts.size(), per_side[i] > 1);
  }
  pts.insert(pts.end(), outside.begin(), outside.end());
  // The probe: the points where a vertex could go (off the border band), each as a vertex of
  // no triangle at the tile's surface there; the edits then give it the height a vertex there
  // would get (they work vertex by vertex).
  TileWork probe;
  std::vector<P2> probe_pts;
  std::vector<uint8_t> probe_strict;
  const MeshSurface before(plain);
  const double band = border_band(box);
  size_t beyond_count = 0;  // the last points: those of `outside`
  for (size_t i = 0; i < pts.size(); ++i)
    if (const auto z = before.height(pts[i][0], pts[i][1]);
        z && clear_of_border(pts[i], box, band)) {
      probe.mesh.add(pts[i][0], pts[i][1], *z, 0, 0);
      probe_pts.push_back(pts[i]);
      probe_strict.push_back(i < strict.size() && strict[i]);
      beyond_count += i >= pts.size() - outside.size();
    }
  const std::vector<double> as_read = probe.mesh.z;
  const size_t first_beyond = probe_pts.size() - beyond_count;
  const std::vector<uint8_t> judged = settled(probe_pts, first_beyond, all_ops, all_bounds);
  apply(probe);
  // Whether a surface reading `zt` at p misses what the level should be there: within the bound
  // of what the edits ask for where they reach p. Beyond them, the level may move by half its
  // bound from the level as read; farther only as long as it stays within the bound of the
  // source's finest surface, or no farther from it than the level as read was: a removed
  // building's smear over the level may go, the ground beside a pit may not sag (the finest
  // surface is read only where the level moved that much). A point looked at only for the ground
  // beyond the edits (`beyond`) misses nothing where an edit reaches it: another edit's own
  // points judge it there, and a blend band narrower than the samples cannot be followed. (Unless
  // the edits settle it exactly, `settled`: a probe point of this edit's is then as good as any.)
  // On the tile's outline the finest surface is not looked at (`outline`): the tile across
  // decides the same split, and its finest tiles are not among this file's inputs; half the
  // bound is all a move may take there.
  auto misses = [&](const P2& p, double zt, double read, double target, bool beyond,
                    bool outline = false, bool half = false) {
    if (target != read)
      return !beyond && std::fabs(zt - target) > (half ? kStrictShare : 1.0) * bound;
    if (!(std::fabs(zt - read) > 0.5 * bound)) return false;
    const auto f =
        source_finest && !outline ? source_finest->height(p[0], p[1], t.key) : std::nullopt;
    return !f || std::fabs(zt - *f) > std::max(bound, std::fabs(read - *f));
  };
  // Where the edits stop along the edges of the vertices they moved, the points that miss.
  auto exits_missing = [&](const MeshSurface& trial_at, const std::vector<double>& z_before,
                           std::vector<P2>& inner, std::vector<P2>& border) {
    std::vector<P2> in_tile;
    std::vector<OutlineExit> on_outline;
    exit_points(w.mesh, z_before, all_ops, all_bounds, 0.25 * bound, spacing, in_tile, on_outline);
    // Inside the tile, as the probe's points. On its outline, the heights interpolated along the
    // border edge itself, as the tile across computes them from the same two border vertices
    // (not by point location, which may find a point exactly on the outline on one side only).
    TileWork at;
    std::vector<P2> where;
    std::vector<double> zt;
    for (const P2& p : in_tile)
      if (const auto z = before.height(p[0], p[1]))
        if (const auto h = trial_at.height(p[0], p[1]))
          at.mesh.add(p[0], p[1], *z, 0, 0), where.push_back(p), zt.push_back(*h);
    const size_t first_outline = where.size();
    auto lerp = [](const std::vector<double>& z, const OutlineExit& e) {
      return z[e.a] + e.f * (z[e.b] - z[e.a]);
    };
    for (const OutlineExit& e : on_outline) {
      at.mesh.add(e.p[0], e.p[1], lerp(z_before, e), 0, 0);
      where.push_back(e.p), zt.push_back(lerp(w.mesh.z, e));
    }
    const std::vector<double> read = at.mesh.z;
    const std::vector<uint8_t> exact = settled(where, 0, all_ops, all_bounds);
    apply(at);
    for (size_t i = 0; i < where.size(); ++i) {
      if (!misses(where[i], zt[i], read[i], at.mesh.z[i], !exact[i], i >= first_outline)) continue;
      if (i >= first_outline)
        border.push_back(where[i]);
      else if (clear_of_border(where[i], box, band))
        inner.push_back(where[i]);
    }
  };
  // The outline first, once: each of its edges near an edit split where the edits' heights
  // along it (outline_profile) leave the straight line between its vertices by more than half the
  // bound, as a polyline is simplified (Douglas-Peucker, from the end first in position order).
  // The tile across makes the same splits from the same edge and edits; the rounds below split
  // the outline only where the edits stop (exit points).
  std::vector<P2> on_border;
  {
    std::vector<OutlineExit> profile;
    outline_profile(w.mesh, all_bounds, spacing, profile);
    TileWork at;
    for (const OutlineExit& e : profile)
      at.mesh.add(e.p[0], e.p[1], w.mesh.z[e.a] + e.f * (w.mesh.z[e.b] - w.mesh.z[e.a]), 0, 0);
    apply(at);
    for (size_t i = 0, j = 0; i < profile.size(); i = j) {
      while (j < profile.size() && profile[j].a == profile[i].a && profile[j].b == profile[i].b)
        ++j;
      simplify_profile(profile, at.mesh.z, i, j - 1, 0.5 * bound, on_border);
    }
    split_outline_edges(w.mesh, on_border);
  }
  std::vector<double> z0 = w.mesh.z;
  apply(w);  // the trial: the edits on the level's own vertices
  // Where the trial misses by more than the bound, the probe's point becomes a vertex; the edits
  // are applied again to the tile as read with all the points so far, and the points not yet in
  // are checked again (a new vertex reshapes its neighbours' triangles), a few rounds.
  std::vector<P2> added;
  std::vector<uint8_t> in(probe_pts.size(), 0);
  for (int round = 0; round < kRounds; ++round) {
    const MeshSurface trial_at(w.mesh);
    size_t found = 0;
    for (size_t i = 0; i < probe_pts.size(); ++i) {
      if (in[i]) continue;
      const P2& p = probe_pts[i];
      const auto zt = trial_at.height(p[0], p[1]);
      if (zt && misses(p, *zt, as_read[i], probe.mesh.z[i], i >= first_beyond && !judged[i], false,
                       probe_strict[i]))
        in[i] = 1, added.push_back(p), ++found;
    }
    const size_t had = added.size() + on_border.size();
    exits_missing(trial_at, z0, added, on_border);
    found += added.size() + on_border.size() - had;
    if (found == 0) return;
    w.mesh = plain;  // (apply() sets everything else the trial changed in w)
    w.touch.clear();
    split_outline_edges(w.mesh, on_border);
    const size_t first_point = w.mesh.size();  // (border splits keep their edge's own height)
    insert_level_points(w, added, box, kFlipShare * bound);
    // Each new vertex starts at the tile's surface as read, as its probe point did (a flip
    // around an earlier point may have reshaped the triangle it was interpolated from).
    for (size_t v = first_point; v < w.mesh.size(); ++v)
      if (const auto z = before.height(w.mesh.x[v], w.mesh.y[v])) w.mesh.z[v] = *z;
    z0 = w.mesh.z;
    apply(w);
  }
}

}  // namespace r3dm::exec
