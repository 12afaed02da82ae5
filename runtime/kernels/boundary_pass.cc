#include "runtime/kernels/boundary_pass.h"

#include <algorithm>
#include <cmath>

#include "runtime/kernels/box_grid.h"
#include "runtime/kernels/tri_mesh.h"

namespace r3dm {

namespace {

constexpr double kSnap = kBoundarySnap;

double dist(const P2& a, const P2& b) { return std::hypot(a[0] - b[0], a[1] - b[1]); }

// A segment's box grown by the snap distance: where it may make an event.
BoxGrid::Box seg_box(const P2& a, const P2& b) {
  return {std::min(a[0], b[0]) - kSnap, std::min(a[1], b[1]) - kSnap, std::max(a[0], b[0]) + kSnap,
          std::max(a[1], b[1]) + kSnap};
}

// The segments bucketed over the square: the candidates near a border edge.
BoxGrid segment_grid(const std::vector<Segment2>& s, const BoxGrid::Box& sq) {
  std::vector<BoxGrid::Box> boxes;
  for (const Segment2& x : s) boxes.push_back(seg_box(x[0], x[1]));
  return BoxGrid(boxes, sq);
}

// Where segment (p, q) crosses edge (a, b) (both in lexicographic order) properly, as a
// parameter from a, by exact orientation signs; -1: nowhere. A segment that only touches the
// border (an end on it, or lying along it) makes no event: the neighbour across may not have
// its edit at all (the plan gives an edit the tiles its area overlaps), and the segment's part
// within the border band is not inserted either (see interior()).
double border_event(const P2& a, const P2& b, const P2& p, const P2& q) {
  const double dp = orient2(a, b, p), dq = orient2(a, b, q);
  if (dp == 0 || dq == 0 || (dp > 0) == (dq > 0)) return -1;
  const double da = orient2(p, q, a), db = orient2(p, q, b);
  if (da == 0) return 0;
  if (db == 0) return 1;
  if ((da > 0) == (db > 0)) return -1;
  return da / (da - db);
}

class Pass {
 public:
  Pass(WorldMesh& m, std::vector<Segment2> segs, const std::array<double, 4>& sq,
       BoundaryPassStats& st)
      : tm_(m),
        segs_(std::move(segs)),
        sq_(sq),
        band_(border_band(sq)),
        grid_(segment_grid(segs_, sq)),
        st_(st) {}

  void run() {
    border();
    for (size_t i = 0; i < segs_.size(); ++i) interior(i);
    tm_.finish();
  }

 private:
  // Every border edge split once, at all its events: the same points in both neighbours.
  void border() {
    std::vector<std::array<uint32_t, 2>> edges;
    for (auto [t, k] : tm_.boundary_edges())
      edges.push_back({tm_.tri(t).v[size_t(k)], tm_.tri(t).v[size_t((k + 1) % 3)]});
    for (const auto& e : edges) {
      const bool fw = !lex_less2(tm_.pt(e[1]), tm_.pt(e[0]));
      const uint32_t lo = fw ? e[0] : e[1], hi = fw ? e[1] : e[0];
      const P2 a = tm_.pt(lo), b = tm_.pt(hi);
      const double len = dist(a, b);
      std::vector<std::pair<double, uint32_t>> ev;  // (parameter from lo, segment)
      grid_.query(seg_box(a, b), near_);
      for (uint32_t i : near_) {
        const double s = border_event(a, b, segs_[i][0], segs_[i][1]);
        if (s >= 0) ev.push_back({s, i});
      }
      if (ev.empty()) continue;
      std::sort(ev.begin(), ev.end());
      std::vector<double> cuts;  // one per cluster within the snap distance, its smallest; none
                                 // within it of the edge's own vertices
      for (const auto& [s, i] : ev)
        if (s * len >= kSnap && (1 - s) * len >= kSnap &&
            (cuts.empty() || (s - cuts.back()) * len >= kSnap))
          cuts.push_back(s);
      if (cuts.empty()) continue;
      auto [t, k] = find_edge(e[0], e[1]);
      st_.border_splits += tm_.split_boundary_edge(t, k, cuts).size();
    }
  }

  std::pair<int32_t, int> find_edge(uint32_t a, uint32_t b) {
    tm_.incident(a, around_);
    for (auto [t, i] : around_)
      if (tm_.tri(t).v[size_t((i + 1) % 3)] == b) return {t, i};
    return {-1, -1};  // unreachable: (a, b) is an edge
  }

  // Within the border band: so close to the outline that a reader (inspect --check, with its
  // tolerance of 1e-6 x the tile side) would take a vertex there for a border vertex.
  bool in_band(const P2& p) const {
    return std::min({p[0] - sq_[0], sq_[2] - p[0], p[1] - sq_[1], sq_[3] - p[1]}) < band_;
  }
  bool on_outline(uint32_t v) const {
    const P2 p = tm_.pt(v);
    return p[0] == sq_[0] || p[0] == sq_[2] || p[1] == sq_[1] || p[1] == sq_[3];
  }
  // A point in the band becomes the nearest outline vertex among `cands`, since only border()
  // may add vertices there (-1 when none of them is on the outline).
  int64_t band_vertex(const P2& p, std::initializer_list<uint32_t> cands) const {
    int64_t best = -1;
    double d = 1e300;
    for (uint32_t v : cands)
      if (on_outline(v) && dist(tm_.pt(v), p) < d) d = dist(tm_.pt(v), p), best = v;
    return best;
  }

  // The segment's part inside the inner square (the square less the border band) as a chain of
  // edges. Its parts in the band are represented by its border vertices alone (made by
  // border()): they lie within the band's width of the outline, and a walk there would make
  // vertices that a reader takes for border vertices, or run along a grazing segment for metres.
  void interior(size_t i) {
    const P2 p = segs_[i][0], q = segs_[i][1];
    const double b = 1.01 * band_;  // (a clipped end lands on the inner square, not in the band)
    double t0 = 0, t1 = 1;          // Liang-Barsky clip against the inner square
    const double d[2] = {q[0] - p[0], q[1] - p[1]};
    for (int k = 0; k < 2; ++k) {
      const double lo = sq_[size_t(k)] + b, hi = sq_[size_t(k) + 2] - b;
      if (d[k] == 0) {
        if (p[size_t(k)] <= lo || p[size_t(k)] >= hi) return;
        continue;
      }
      double a0 = (lo - p[size_t(k)]) / d[k], a1 = (hi - p[size_t(k)]) / d[k];
      if (a0 > a1) std::swap(a0, a1);
      t0 = std::max(t0, a0), t1 = std::min(t1, a1);
    }
    if (t1 <= t0) return;
    auto at = [&](double t) { return P2{p[0] + t * d[0], p[1] + t * d[1]}; };
    const P2 e0 = t0 > 0 ? at(t0) : p, e1 = t1 < 1 ? at(t1) : q;
    if (dist(e0, e1) < kSnap) return;
    const int64_t u = insert_point(e0), v = insert_point(e1);
    if (u >= 0 && v >= 0 && u != v) join(uint32_t(u), uint32_t(v));
  }

  // A vertex at p (an existing one within the snap distance, or a new one on an edge or inside
  // a triangle); -1 if p is outside the mesh.
  int64_t insert_point(const P2& p) {
    const TriMesh::Location l = tm_.locate(p, kSnap);
    if (l.tri < 0) return -1;
    const TriMesh::Tri& T = tm_.tri(l.tri);
    if (l.vertex >= 0) return T.v[size_t(l.vertex)];
    if (in_band(p))
      if (int64_t v = band_vertex(p, {T.v[0], T.v[1], T.v[2]}); v >= 0) return v;
    if (l.edge < 0) return tm_.split_triangle(l.tri, p);
    const uint32_t a = T.v[size_t(l.edge)], b = T.v[size_t((l.edge + 1) % 3)];
    const P2 pa = tm_.pt(a), pb = tm_.pt(b);
    if (T.n[size_t(l.edge)] < 0) {  // border edges are only split by border(): stay off them
      if (std::fabs(orient2(pa, pb, p)) / dist(pa, pb) > 1e-6) return tm_.split_triangle(l.tri, p);
      return dist(p, pa) <= dist(p, pb) ? a : b;
    }
    return tm_.split_edge(l.tri, l.edge, tm_.edge_param(l.tri, l.edge, p));
  }

  // The line a walk follows, U to V.
  struct Line {
    P2 U, V;
    double len;
    Line(const P2& u, const P2& v) : U(u), V(v), len(dist(u, v)) {}
    double along(const P2& x) const {
      return ((x[0] - U[0]) * (V[0] - U[0]) + (x[1] - U[1]) * (V[1] - U[1])) / (len * len);
    }
    double off(const P2& x) const { return orient2(U, V, x) / len; }  // signed distance
  };

  // Makes u-v a chain of edges: walks from u towards v, through vertices within the snap
  // distance of the line and splitting the edges it crosses. Where the predicates disagree with
  // the line (it grazes the border, or an earlier path within the snap distance moved the walk
  // off it) the line is aimed again from the vertex reached, once per vertex.
  //
  // When the walk still gets stuck (the line grazes a vertex, or runs along an earlier path just
  // beyond the snap distance), the rest follows one fixed line from there (scan_join).
  void join(uint32_t u, uint32_t v) {
    seen_.clear();
    Line line(tm_.pt(u), tm_.pt(v));
    uint32_t w = u;
    bool aimed_here = true;
    for (size_t guard = 0; w != v; ++guard) {
      if (guard > tm_.triangles() + 16) return scan_join(w, v);
      const int64_t next = step(line, w, v);
      if (next >= 0) {
        w = uint32_t(next), aimed_here = false;
      } else if (!aimed_here) {
        line = Line(tm_.pt(w), tm_.pt(v)), aimed_here = true;
      } else {
        return scan_join(w, v);
      }
    }
  }

  // The rest of a stuck walk, along the fixed line from w to v: a step of the walk where it makes
  // progress, else the next event found by scanning the triangles along the line (scan_step).
  // Every move goes forward along that one line, so it ends; the guard only bounds a defect. (A
  // scan for every event was quadratic: a line along a pile of footprint edges drawn to touch
  // crosses thousands of slivers, and a cap of 4096 events left such an edge out, a 1.9 m dent
  // in a flattened pad.)
  void scan_join(uint32_t w, uint32_t v) {
    const Line line(tm_.pt(w), tm_.pt(v));
    for (size_t guard = 0; w != v; ++guard) {
      if (guard > 4 * tm_.triangles() + 4096) return ++st_.walk_failures, void();
      int64_t next = step(line, w, v);
      if (next < 0) next = scan_step(line, w, v);
      if (next < 0) return ++st_.walk_failures, void();
      w = uint32_t(next);
    }
  }

  // The walk's fallback: from w, the nearest event along the line to v among the triangles along
  // it (near_line): a vertex within the snap distance of the line, else the nearest proper
  // crossing of an edge, which is split. -1 when there is none, or it would split a border edge
  // or go into the border band. O(triangles along the line).
  int64_t scan_step(const Line& line, uint32_t w, uint32_t v) {
    const double sw = line.along(tm_.pt(w));
    double best = 2;
    int64_t vert = -1;
    int32_t et = -1;
    int ek = -1;
    P2 cross{0, 0};  // the crossing of edge ek of et
    for (int32_t t : near_line(w, line)) {
      const TriMesh::Tri& T = tm_.tri(t);
      for (int k = 0; k < 3; ++k) {
        const uint32_t a = T.v[size_t(k)], b = T.v[size_t((k + 1) % 3)];
        const P2 pa = tm_.pt(a), pb = tm_.pt(b);
        const double sa = a == v ? 1 : line.along(pa);
        // (v itself even from a little past it: a vertex the walk reached within the snap
        // distance of v, which no edge joins to it, ends the line there.)
        const bool v_here = a == v && (sa > sw + 1e-12 || dist(pa, tm_.pt(w)) <= kSnap);
        if (a != w && sa < best &&
            (v_here || (a != v && std::fabs(line.off(pa)) < kSnap && sa > sw + 1e-12 &&
                        sa * line.len < line.len + kSnap)))
          best = sa, vert = a, et = -1;
        const double da = line.off(pa), db = line.off(pb);
        if (!((da < 0 && db > 0) || (da > 0 && db < 0))) continue;
        const double r = da / (da - db);
        const P2 c{pa[0] + r * (pb[0] - pa[0]), pa[1] + r * (pb[1] - pa[1])};
        const double sc = line.along(c);
        if (sc > sw + 1e-12 && sc < 1 && sc < best && dist(c, pa) >= kSnap && dist(c, pb) >= kSnap)
          best = sc, vert = -1, et = t, ek = k, cross = c;
      }
    }
    if (vert >= 0) return vert;
    if (et < 0 || tm_.tri(et).n[size_t(ek)] < 0 || in_band(cross)) return -1;
    return tm_.split_edge(et, ek, tm_.edge_param(et, ek, cross));
  }

  // The triangles that meet the line's corridor (within the snap distance of it, between its
  // ends) and connect to w through such triangles: where scan_join's events can be, found by a
  // flood from w, so the scan stays near the line.
  std::vector<int32_t> near_line(uint32_t w, const Line& line) {
    auto meets = [&](int32_t t) {
      double o0 = 1e300, o1 = -1e300, s0 = 1e300, s1 = -1e300;
      for (uint32_t q : tm_.tri(t).v) {
        const P2 p = tm_.pt(q);
        const double o = line.off(p), a = line.along(p);
        o0 = std::min(o0, o), o1 = std::max(o1, o), s0 = std::min(s0, a), s1 = std::max(s1, a);
      }
      const double ds = kSnap / line.len;
      return o1 >= -kSnap && o0 <= kSnap && s1 >= -ds && s0 <= 1 + ds;
    };
    std::vector<int32_t> out, todo;
    flood_mark_.resize(tm_.triangles(), 0);
    ++flood_round_;
    tm_.incident(w, around_);
    for (auto [t, i] : around_) todo.push_back(t), flood_mark_[size_t(t)] = flood_round_;
    while (!todo.empty()) {
      const int32_t t = todo.back();
      todo.pop_back();
      out.push_back(t);
      for (int32_t n : tm_.tri(t).n)
        if (n >= 0 && flood_mark_[size_t(n)] != flood_round_) {
          flood_mark_[size_t(n)] = flood_round_;
          if (meets(n)) todo.push_back(n);
        }
    }
    std::sort(out.begin(), out.end());  // (the scan's ties are then broken as before: by index)
    return out;
  }

  // Whether this walk already moved to border vertex b instead of a point in the band (then it
  // must not again: two border vertices would take turns).
  bool band_seen(uint32_t b) {
    if (std::find(seen_.begin(), seen_.end(), b) != seen_.end()) return true;
    seen_.push_back(b);
    return false;
  }

  // One step of a walk from w: the next vertex on the way to v (a neighbour on the line, a
  // vertex of the crossed edge within the snap distance, a border vertex instead of a point in
  // the band, or the new vertex splitting the crossed edge); -1 when no step makes progress.
  int64_t step(const Line& line, uint32_t w, uint32_t v) {
    const double sw = line.along(tm_.pt(w));
    tm_.incident(w, around_);
    int64_t next = -1;  // a neighbour on the line ahead, v itself included
    double snext = 2;
    for (auto [t, i] : around_)
      for (int o : {1, 2}) {
        const uint32_t x = tm_.tri(t).v[size_t((i + o) % 3)];
        const double s = x == v ? 1 : line.along(tm_.pt(x));
        const bool on = std::fabs(line.off(tm_.pt(x))) < kSnap && s > sw;
        if ((x == v || (on && s * line.len < line.len + kSnap)) && s < snext) snext = s, next = x;
      }
    if (next >= 0) return next;
    int32_t ct = -1;  // else the wedge the line leaves through: x right of it, y left
    int ck = -1;
    for (auto [t, i] : around_) {
      const uint32_t x = tm_.tri(t).v[size_t((i + 1) % 3)], y = tm_.tri(t).v[size_t((i + 2) % 3)];
      if (line.off(tm_.pt(x)) < 0 && line.off(tm_.pt(y)) > 0) ct = t, ck = (i + 1) % 3;
    }
    if (ct < 0) return -1;
    const TriMesh::Tri T = tm_.tri(ct);
    const uint32_t x = T.v[size_t(ck)], y = T.v[size_t((ck + 1) % 3)];
    const bool fw = !lex_less2(tm_.pt(y), tm_.pt(x));
    const uint32_t ia = fw ? x : y, ib = fw ? y : x;
    const P2 a = tm_.pt(ia), b = tm_.pt(ib);
    const double da = line.off(a), db = line.off(b), s = da / (da - db);
    const P2 c{a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1])};
    const double sc = line.along(c);
    if (sc <= sw || sc * line.len > line.len + kSnap) return -1;
    // Through a vertex of the edge, when it lies ahead: one behind (two vertices closer than the
    // snap, one on each side of the crossing) would send the walk back and forth between them.
    auto ahead = [&](uint32_t x2) { return line.along(tm_.pt(x2)) > sw ? int64_t(x2) : -1; };
    if (dist(c, a) < kSnap) return ahead(ia);
    if (dist(c, b) < kSnap) return ahead(ib);
    // An edge almost parallel to the line: the crossing is ill-conditioned and may land far from
    // the line; go through the edge's end nearer the line instead (within about the snap).
    if (std::fabs(line.off(c)) > kSnap) return ahead(std::fabs(da) <= std::fabs(db) ? ia : ib);
    if (T.n[size_t(ck)] < 0) return -1;  // would leave the tile
    if (in_band(c))  // (even one a little behind: the path stays within the band's width)
      if (int64_t bv = band_vertex(c, {x, y}); bv >= 0 && !band_seen(uint32_t(bv))) return bv;
    return tm_.split_edge(ct, ck, s);
  }

  TriMesh tm_;
  std::vector<Segment2> segs_;
  std::array<double, 4> sq_;
  double band_;
  BoxGrid grid_;
  std::vector<uint32_t> near_;  // scratch: grid_'s answer
  BoundaryPassStats& st_;
  std::vector<std::pair<int32_t, int>> around_;
  std::vector<uint32_t> seen_;        // border vertices the current walk moved to from the band
  std::vector<uint32_t> flood_mark_;  // near_line's visited triangles (== flood_round_)
  uint32_t flood_round_ = 0;
};

}  // namespace

BoundaryPassStats insert_boundaries(WorldMesh& m, const std::vector<Segment2>& segments) {
  BoundaryPassStats st;
  if (m.tri.empty() || segments.empty()) return st;
  std::array<double, 4> sq{m.x[0], m.y[0], m.x[0], m.y[0]};
  for (size_t v = 0; v < m.size(); ++v)
    sq = {std::min(sq[0], m.x[v]), std::min(sq[1], m.y[v]), std::max(sq[2], m.x[v]),
          std::max(sq[3], m.y[v])};
  std::vector<Segment2> segs;  // canonical, reaching the square, not shorter than the snap
  for (Segment2 s : segments) {
    if (lex_less2(s[1], s[0])) std::swap(s[0], s[1]);
    const auto b = seg_box(s[0], s[1]);
    if (b[2] < sq[0] || b[0] > sq[2] || b[3] < sq[1] || b[1] > sq[3]) continue;
    if (dist(s[0], s[1]) < kSnap) continue;
    segs.push_back(s);
  }
  st.segments = segs.size();
  if (segs.empty()) return st;
  const size_t before = m.size();
  Pass(m, std::move(segs), sq, st).run();
  st.vertices_added = m.size() - before;
  return st;
}

}  // namespace r3dm
