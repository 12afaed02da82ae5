#include "runtime/kernels/flat_merge.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

#include "runtime/kernels/ear_clip.h"
#include "runtime/kernels/geom2.h"

namespace r3dm {
namespace {

using Tri = std::array<uint32_t, 3>;

// The triangle's corners starting at v (one of them), in the same (counter-clockwise) order.
Tri from(const Tri& t, uint32_t v) {
  const int k = t[0] == v ? 0 : t[1] == v ? 1 : 2;
  return {v, t[(k + 1) % 3], t[(k + 2) % 3]};
}

// A vertex's link above this size is left alone: ear clipping is cubic in it, and such a vertex
// is rare (the last vertex inside a large flat polygon).
constexpr size_t kMaxLink = kMaxEarPolygon;

struct Work {
  WorldMesh& m;
  std::vector<Tri> t;
  std::vector<uint8_t> dead;
  // Per triangle: the vertical error its part of the surface may have against the mesh as given
  // (tol), and a bound on the error it has (err).
  std::vector<double> tol, err;
  // Triangles at each vertex: the input's in CSR form, those made by fills in `extra` (most
  // vertices never get any, so no allocation per vertex).
  std::vector<uint32_t> first, csr;
  // extra: per vertex a list in insertion order (head, tail into `node`), one pool for all.
  static constexpr uint32_t kNone = ~0u;
  std::vector<std::array<uint32_t, 2>> ends;  // (first node, last node) per vertex
  std::vector<std::array<uint32_t, 2>> node;  // (triangle, next node)
  std::vector<uint32_t> star;  // scratch: the live triangles at the vertex being looked at
  // Scratch of the vertex being looked at (no allocation per vertex): its star triangles as
  // (a, b, triangle), its link vertices relative to it by position in the link, and its own
  // position relative to itself (origin: (0, 0) for any vertex that gets that far, computed all the
  // same so that every quantity is the one the vertex indices gave).
  std::vector<std::array<uint32_t, 3>> next;
  std::vector<P2> at;
  P2 origin{};

  explicit Work(WorldMesh& mesh)
      : m(mesh), first(mesh.size() + 1, 0), ends(mesh.size(), {kNone, kNone}) {
    t.reserve(m.tri.size() / 3 * 3);
    for (size_t i = 0; i + 2 < m.tri.size(); i += 3)
      t.push_back({m.tri[i], m.tri[i + 1], m.tri[i + 2]});
    for (const Tri& tr : t)
      for (uint32_t v : tr) ++first[v + 1];
    for (size_t v = 0; v < m.size(); ++v) first[v + 1] += first[v];
    csr.resize(first.back());
    std::vector<uint32_t> fill_at(first.begin(), first.end() - 1);
    for (size_t i = 0; i < t.size(); ++i)
      for (uint32_t v : t[i]) csr[fill_at[v]++] = uint32_t(i);
    dead.assign(t.size(), 0);
    err.assign(t.size(), 0), tol.assign(t.size(), 0);
    // (Room for twice as many triangles again from fills, without regrowing on the way.)
    dead.reserve(t.capacity()), err.reserve(t.capacity()), tol.reserve(t.capacity());
    node.reserve(3 * (t.capacity() - t.size()));
  }
  // The live triangles at v, into `star`.
  void gather(uint32_t v) {
    star.clear();
    for (uint32_t k = first[v]; k < first[v + 1]; ++k)
      if (!dead[csr[k]]) star.push_back(csr[k]);
    for (uint32_t n = ends[v][0]; n != kNone; n = node[n][1])
      if (!dead[node[n][0]]) star.push_back(node[n][0]);
  }
  void add(const Tri& tr, double tr_tol, double tr_err) {
    t.push_back(tr);
    dead.push_back(0);
    tol.push_back(tr_tol), err.push_back(tr_err);
    for (uint32_t q : tr) {
      const uint32_t n = uint32_t(node.size());
      node.push_back({uint32_t(t.size() - 1), kNone});
      if (ends[q][1] == kNone)
        ends[q][0] = n;
      else
        node[ends[q][1]][1] = n;
      ends[q][1] = n;
    }
  }
  P2 rel(uint32_t v, uint32_t o) const { return {m.x[v] - m.x[o], m.y[v] - m.y[o]}; }
};

// The star's corners as (a, b, triangle) for each star triangle (v, a, b) into w.next, and the
// first of its largest triangles into `ref` (twice its area into `area`); false when one is not
// counter-clockwise (an inverted or degenerate one: the link may not be simple, and no fill of it
// is safe). Sets w.origin.
bool ccw_star(Work& w, uint32_t v, Tri& ref, double& area) {
  w.origin = w.rel(v, v);
  w.next.clear();
  area = 0;
  for (uint32_t i : w.star) {
    const Tri r = from(w.t[i], v);
    const double a = orient2(w.origin, w.rel(r[1], v), w.rel(r[2], v));
    if (!(a > 0)) return false;
    if (a > area) area = a, ref = r;
    w.next.push_back({r[1], r[2], i});
  }
  return true;
}

// The link of v (the third vertices of w.next's triangles) in counter-clockwise order into
// `link`, with tris[i] the star triangle (v, link[i], link[i + 1]); false when v is not an
// interior manifold vertex. Fills w.at with the link's positions relative to v.
bool link_of(Work& w, uint32_t v, std::vector<uint32_t>& link, std::vector<uint32_t>& tris) {
  const std::vector<std::array<uint32_t, 3>>& next = w.next;  // (a, b, triangle) of (v, a, b)
  // (A star has at most kMaxLink triangles: linear searches beat sorting them.)
  const size_t n = next.size();
  std::array<uint32_t, kMaxLink> a;
  for (size_t i = 0; i < n; ++i) a[i] = next[i][0];
  // The walk starts at the smallest first corner, as it did when `next` was sorted. A star that
  // is not manifold (two triangles with one first corner) is found by the walk itself: it
  // reaches only the first of the two, so it cannot visit all n triangles once and close.
  size_t k = 0;
  for (size_t i = 1; i < n; ++i)
    if (a[i] < a[k]) k = i;
  static_assert(kMaxLink <= 64, "one bit per star triangle");
  uint64_t seen = 0;
  link.resize(n), tris.resize(n);
  link[0] = a[k];
  for (size_t step = 0; step < n; ++step) {
    if (seen >> k & 1) return false;  // a triangle twice: not manifold
    seen |= uint64_t(1) << k;
    tris[step] = next[k][2];
    const uint32_t b = next[k][1];
    if (b == link[0]) {
      if (step + 1 != n) return false;
      w.at.resize(n);
      for (size_t i = 0; i < n; ++i) w.at[i] = w.rel(link[i], v);
      return true;
    }
    if (step + 1 == n) return false;  // (not closed after n triangles)
    link[step + 1] = b;
    k = 0;
    while (k < n && a[k] != b) ++k;
    if (k == n) return false;  // open fan: on the outline
  }
  return false;
}

// How far v and the other vertices of its triangles lie from one affine function of (x, y) in z
// (the largest residual), when within `tol`, and in u and v within `uv_tol`; nullopt otherwise.
// Any fill of such a star moves the surface by at most twice that residual, since both the old
// and the new triangles interpolate values that close to the one plane. For a star that passed
// ccw_star and link_of (the plane is taken from its largest triangle `ref`; the vertices of its
// triangles are v and the link's, each looked at once: the result is a max and a test of all).
std::optional<double> flat(const Work& w, uint32_t v, const std::vector<uint32_t>& link,
                           const Tri& ref, double area, double tol, double uv_tol) {
  if (!(area > 0)) return std::nullopt;
  const uint32_t a = ref[1], b = ref[2];
  const P2 pa = w.rel(a, v), pb = w.rel(b, v);
  const double xa = pa[0], ya = pa[1], xb = pb[0], yb = pb[1];
  auto residual = [&](auto value, double t) {
    const double fa = value(a) - value(v), fb = value(b) - value(v);
    const double gx = (fa * yb - fb * ya) / area, gy = (xa * fb - xb * fa) / area;
    double worst = 0;
    auto one = [&](uint32_t q, const P2& p) {
      const double r = std::fabs(value(v) + gx * p[0] + gy * p[1] - value(q));
      worst = std::max(worst, r);
      return r <= t;  // (NaN is not flat)
    };
    if (!one(v, w.origin)) return -1.0;
    for (size_t k = 0; k < link.size(); ++k)
      if (!one(link[k], w.at[k])) return -1.0;
    return worst;
  };
  const WorldMesh& m = w.m;
  const double rz = residual([&](uint32_t q) { return m.z[q]; }, tol);
  if (rz < 0 || residual([&](uint32_t q) { return double(m.u[q]); }, uv_tol) < 0 ||
      residual([&](uint32_t q) { return double(m.v[q]); }, uv_tol) < 0)
    return std::nullopt;
  return rz;
}

// How far a fill of v's hole lies from v's star, per star triangle tris[i]: the largest
// difference in z (dz) and in texture coordinates (duv) over it. Both surfaces are linear on the
// cells their edges cut each other into, so the largest difference is at a cell corner: v itself,
// a link vertex (where the two agree), or a point where a spoke (v, link[k]) crosses a new edge.
// False when v lies in none of the new triangles (a numerical failure), and as soon as some star
// triangle's error bound plus dz or duv is known to exceed its tolerance or uv_tol (dz and duv
// only grow: the fill would be refused, and the rest is not computed).
bool deviation(const Work& w, uint32_t v, const std::vector<uint32_t>& link,
               const std::vector<uint32_t>& tris, const std::vector<PTri>& fill, double uv_tol,
               std::vector<double>& dz, std::vector<double>& duv) {
  const WorldMesh& m = w.m;
  const std::vector<P2>& at = w.at;
  const size_t n = link.size();
  const P2 o{0, 0};  // v, relative to itself
  // v's own difference: in the new triangle that holds it best (largest smallest barycentric).
  double best = -1e300, z0 = 0, u0 = 0, v0 = 0;
  for (const PTri& f : fill) {
    const double la = orient2(at[f[1]], at[f[2]], o), lb = orient2(at[f[2]], at[f[0]], o),
                 lc = orient2(at[f[0]], at[f[1]], o), a = la + lb + lc;
    if (!(a > 0) || std::min({la, lb, lc}) / a <= best) continue;
    best = std::min({la, lb, lc}) / a;
    auto val = [&](auto get) {
      return (la * get(link[f[0]]) + lb * get(link[f[1]]) + lc * get(link[f[2]])) / a;
    };
    z0 = val([&](uint32_t q) { return m.z[q]; });
    u0 = val([&](uint32_t q) { return double(m.u[q]); });
    v0 = val([&](uint32_t q) { return double(m.v[q]); });
  }
  if (!(best >= -1e-9)) return false;
  const double dv = std::fabs(z0 - m.z[v]);
  const double dt = std::max(std::fabs(u0 - m.u[v]), std::fabs(v0 - m.v[v]));
  dz.assign(n, dv), duv.assign(n, dt);
  auto fits = [&](size_t i) {
    return w.err[tris[i]] + dz[i] <= w.tol[tris[i]] && duv[i] <= uv_tol;  // (false for NaN)
  };
  for (size_t i = 0; i < n; ++i)
    if (!fits(i)) return false;
  auto lerp = [](double s, double a, double b) { return a + s * (b - a); };
  for (const PTri& f : fill)
    for (size_t e = 0; e < 3; ++e) {
      const size_t ia = f[e], ib = f[(e + 1) % 3];
      if (ib == (ia + 1) % n || ia > ib) continue;  // a link edge, or the diagonal's other copy
      const uint32_t a = link[ia], b = link[ib];
      const double o1 = orient2(at[ia], at[ib], o);
      for (size_t k = 0; k < n; ++k) {
        if (k == ia || k == ib) continue;
        const uint32_t L = link[k];
        const double o2 = orient2(at[ia], at[ib], at[k]);
        if (!((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0))) continue;  // (o3, o4 only when needed)
        const double o3 = orient2(o, at[k], at[ia]), o4 = orient2(o, at[k], at[ib]);
        if (!((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0))) continue;
        const double s = o1 / (o1 - o2), r = o3 / (o3 - o4);  // along the spoke, the new edge
        const double d = std::fabs(lerp(s, m.z[v], m.z[L]) - lerp(r, m.z[a], m.z[b]));
        const double du = std::max(std::fabs(lerp(s, m.u[v], m.u[L]) - lerp(r, m.u[a], m.u[b])),
                                   std::fabs(lerp(s, m.v[v], m.v[L]) - lerp(r, m.v[a], m.v[b])));
        for (size_t i : {(k + n - 1) % n, k}) {  // the spoke's two triangles
          dz[i] = std::max(dz[i], d), duv[i] = std::max(duv[i], du);
          if (!fits(i)) return false;
        }
      }
    }
  return true;
}

// Whether the interiors of two counter-clockwise triangles meet (no separating edge; touching
// along an edge or at a corner, within 1e-9 m, is not meeting). Corners relative to v.
using PT = std::array<P2, 3>;
bool overlap(const PT& A, const PT& B) {
  // Boxes apart: some edge of one separates them too (two convex polygons apart have a
  // separating line along an edge), so this only saves the work.
  auto box = [&](const PT& T) {
    std::array<double, 4> b{1e300, 1e300, -1e300, -1e300};
    for (const P2& q : T)
      b = {std::min(b[0], q[0]), std::min(b[1], q[1]), std::max(b[2], q[0]), std::max(b[3], q[1])};
    return b;
  };
  const std::array<double, 4> a = box(A), b = box(B);
  if (a[2] < b[0] || b[2] < a[0] || a[3] < b[1] || b[3] < a[1]) return false;
  auto separates = [&](const PT& P, const PT& Q) {
    for (size_t k = 0; k < 3; ++k) {
      const P2& p = P[k];
      const P2& q = P[(k + 1) % 3];
      const double most = std::max({orient2(p, q, Q[0]), orient2(p, q, Q[1]), orient2(p, q, Q[2])});
      if (most <= 0 || most <= 1e-9 * edge_len(p, q)) return true;  // (the length when needed)
    }
    return false;
  };
  return !separates(A, B) && !separates(B, A);
}

// The ways to fill v's hole, best first: (i, j) cuts it along link[i]-link[j] and fills each side
// on its own, (0, 0) is the plain fill. Where v lies on a straight line between two of its
// neighbours (a footprint's edge, a crease that a boundary insertion split at every crossing),
// the cut keeps the line: first where the line separates two tolerances (an exact inside from
// its blend band), then other such lines (at most two), then the plain fill.
struct Cuts {
  std::array<std::array<size_t, 2>, 3> c;
  size_t n = 0;
  const std::array<size_t, 2>* begin() const { return c.data(); }
  const std::array<size_t, 2>* end() const { return c.data() + n; }
};
Cuts cuts_of(const Work& w, const std::vector<uint32_t>& link, const std::vector<uint32_t>& tris) {
  const size_t n = link.size();
  const std::vector<P2>& at = w.at;
  auto differs = [&](size_t k) { return w.tol[tris[(k + n - 1) % n]] != w.tol[tris[k]]; };
  // The first two lines in (not a tolerance cut, i, j) order: as the pairs come in (i, j) order,
  // the first two tolerance cuts found, then the first two others.
  std::array<std::array<size_t, 2>, 2> tol_cut, other;
  size_t n_tol = 0, n_other = 0;
  for (size_t i = 0; i < n && n_tol < 2; ++i)
    for (size_t j = i + 2; j < n && (i > 0 || j + 1 < n) && n_tol < 2; ++j) {
      const P2 &pa = at[i], &pb = at[j];
      if (pa[0] * pb[0] + pa[1] * pb[1] < 0 &&
          std::fabs(orient2(pa, pb, w.origin)) <= 1e-6 * edge_len(pa, pb)) {
        if (differs(i) && differs(j))
          tol_cut[n_tol++] = {i, j};
        else if (n_other < 2)
          other[n_other++] = {i, j};
      }
    }
  Cuts out;
  for (size_t k = 0; k < n_tol; ++k) out.c[out.n++] = tol_cut[k];
  for (size_t k = 0; k < n_other && out.n < 2; ++k) out.c[out.n++] = other[k];
  out.c[out.n++] = {0, 0};
  return out;
}

// The fill for one cut (cuts_of), by link positions, into `out`; false when ear clipping fails
// on either side.
bool fill_cut(const Work& w, size_t n, std::array<size_t, 2> c, double min_height,
              std::vector<PTri>& out) {
  out.clear();
  std::array<uint32_t, 2 * kMaxLink> pos;
  for (size_t k = 0; k < n; ++k) pos[k] = pos[n + k] = uint32_t(k);
  if (c[0] == c[1]) return clip_ears(w.at, pos.data(), n, min_height, out);
  // link[c0..c1], then link[c1..n) and link[0..c0]: positions c1 .. n + c0 of the doubled list.
  return clip_ears(w.at, pos.data() + c[0], c[1] - c[0] + 1, min_height, out) &&
         clip_ears(w.at, pos.data() + c[1], n - c[1] + c[0] + 1, min_height, out);
}

// A quick necessary test before any fill: every fill puts v's position at a weighted mean of
// its neighbours, so v's own value outside their range by more than the room left is rejected.
// (Over the link: for a star that passed link_of, the other corners of its triangles.)
bool room_for(const Work& w, uint32_t v, const std::vector<uint32_t>& link, double room,
              double uv_tol) {
  const WorldMesh& m = w.m;
  double lo = 1e300, hi = -1e300, ulo = 1e300, uhi = -1e300, vlo = 1e300, vhi = -1e300;
  for (uint32_t q : link) {
    lo = std::min(lo, m.z[q]), hi = std::max(hi, m.z[q]);
    ulo = std::min(ulo, double(m.u[q])), uhi = std::max(uhi, double(m.u[q]));
    vlo = std::min(vlo, double(m.v[q])), vhi = std::max(vhi, double(m.v[q]));
  }
  return m.z[v] >= lo - room && m.z[v] <= hi + room && m.u[v] >= ulo - uv_tol &&
         m.u[v] <= uhi + uv_tol && m.v[v] >= vlo - uv_tol && m.v[v] <= vhi + uv_tol;
}

// Below this much room for error a star is taken for one that must stay exact, and the cheap
// planarity test (flat) screens it before any fill is tried.
constexpr double kExact = 1e-5;

// The tolerance and the error bound of each new triangle f[j] into `props`: the smallest
// tolerance and the largest error of the old triangles it overlaps (all of them when none is
// found: a numerical corner case). dz[k]: the fill's distance over star triangle tris[k].
void props_of(const Work& w, const std::vector<uint32_t>& tris, const std::vector<PTri>& fp,
              const std::vector<double>& dz, std::vector<std::array<double, 2>>& props) {
  const size_t n = tris.size();
  props.clear();
  double tlo = 1e300, thi = 0, elo = 1e300, ehi = 0;
  for (size_t k = 0; k < n; ++k) {
    tlo = std::min(tlo, w.tol[tris[k]]), thi = std::max(thi, w.tol[tris[k]]);
    elo = std::min(elo, w.err[tris[k]] + dz[k]), ehi = std::max(ehi, w.err[tris[k]] + dz[k]);
  }
  // (One tolerance and errors within 1e-9 of each other: which overlaps which cannot matter.)
  if (tlo == thi && ehi - elo <= 1e-9) return props.assign(fp.size(), {tlo, ehi});
  const std::vector<P2>& at = w.at;
  for (const PTri& t : fp) {
    const PT A{at[t[0]], at[t[1]], at[t[2]]};
    std::array<double, 2> p{1e300, 0};
    auto take = [&](size_t k) {
      p = {std::min(p[0], w.tol[tris[k]]), std::max(p[1], w.err[tris[k]] + dz[k])};
    };
    // p is a min and a max over the old triangles it overlaps: the same in any order, and an
    // old triangle that cannot change p needs no overlap test. So those from the new triangle's
    // first corner round come first (it lies over them), and the rest once p is at its bounds.
    for (size_t j = 0, k = t[0]; j < n && !(p[0] <= tlo && p[1] >= ehi); ++j) {
      const double tk = w.tol[tris[k]], ek = w.err[tris[k]] + dz[k];
      if ((tk < p[0] || p[1] < ek) && overlap(A, {w.origin, at[k], at[(k + 1) % n]})) take(k);
      k = k + 1 == n ? 0 : k + 1;
    }
    if (p[0] == 1e300)  // (none found: a numerical corner case; all of them)
      for (size_t k = 0; k < n; ++k) take(k);
    props.push_back(p);
  }
}

// Scratch of thin_within, kept from one vertex to the next (no allocation per vertex).
struct Scratch {
  std::vector<uint32_t> link, tris;
  std::vector<double> dz, duv;
  std::vector<PTri> fp;                      // a fill, by link positions
  std::vector<std::array<double, 2>> props;  // (tolerance, error) of each new triangle
};

// Removes v when it can go (thin_within's contract), its hole filled; whether it did.
bool try_remove(Work& w, uint32_t v, double uv_tol, double min_height, Scratch& s) {
  w.gather(v);
  Tri ref{};
  double area = 0;
  if (w.star.size() < 3 || w.star.size() > kMaxLink || !ccw_star(w, v, ref, area)) return false;
  double room = 0, least = 1e300;  // the most and the least error a star triangle can take
  for (uint32_t i : w.star)
    room = std::max(room, w.tol[i] - w.err[i]), least = std::min(least, w.tol[i] - w.err[i]);
  if (!(room > 0) || !link_of(w, v, s.link, s.tris)) return false;
  const std::vector<uint32_t>& link = s.link;
  const std::vector<uint32_t>& tris = s.tris;
  // A star flat within half the least room needs no cut and no deviation computed (flat()).
  const std::optional<double> planar = flat(w, v, link, ref, area, 0.5 * least, 0.5 * uv_tol);
  if (!planar && (room < kExact || !room_for(w, v, link, room, uv_tol))) return false;
  Cuts cuts;
  cuts.c[cuts.n++] = {0, 0};
  if (!planar) cuts = cuts_of(w, link, tris);
  for (const std::array<size_t, 2>& cut : cuts) {
    if (!fill_cut(w, link.size(), cut, min_height, s.fp)) continue;
    if (planar)
      s.dz.assign(link.size(), 2 * *planar), s.duv.assign(link.size(), 0);
    else if (!deviation(w, v, link, tris, s.fp, uv_tol, s.dz, s.duv))
      continue;
    bool ok = true;
    for (size_t k = 0; k < link.size() && ok; ++k)
      ok = w.err[tris[k]] + s.dz[k] <= w.tol[tris[k]] && s.duv[k] <= uv_tol;  // (false for NaN)
    if (!ok) continue;
    props_of(w, tris, s.fp, s.dz, s.props);
    for (uint32_t i : w.star) w.dead[i] = 1;
    for (size_t k = 0; k < s.fp.size(); ++k) {
      const PTri& t = s.fp[k];
      w.add({link[t[0]], link[t[1]], link[t[2]]}, s.props[k][0], s.props[k][1]);
    }
    return true;
  }
  return false;
}

}  // namespace

FlatMergeStats thin_within(WorldMesh& m, const std::vector<double>& tol,
                           std::vector<uint8_t>& removed, double uv_tol, double min_height,
                           const std::vector<double>* tri_tol) {
  FlatMergeStats st;
  removed.assign(m.size(), 0);
  Work w(m);
  auto tol_of = [&](uint32_t v) { return v < tol.size() && tol[v] > 0 ? tol[v] : 0.0; };
  for (size_t i = 0; i < w.t.size(); ++i)
    w.tol[i] = std::max({tol_of(w.t[i][0]), tol_of(w.t[i][1]), tol_of(w.t[i][2]),
                         tri_tol && i < tri_tol->size() ? (*tri_tol)[i] : 0.0});
  Scratch s;
  for (uint32_t v = 0; v < m.size(); ++v)
    if (tol_of(v) > 0 && try_remove(w, v, uv_tol, min_height, s)) removed[v] = 1, ++st.removed;
  m.tri.clear();
  for (size_t i = 0; i < w.t.size(); ++i)
    if (!w.dead[i]) m.tri.insert(m.tri.end(), w.t[i].begin(), w.t[i].end());
  return st;
}

FlatMergeStats merge_flat(WorldMesh& m, const std::vector<uint8_t>& candidate,
                          std::vector<uint8_t>& removed, double tol, double uv_tol,
                          double min_height) {
  std::vector<double> t(m.size(), 0.0);
  for (size_t v = 0; v < m.size() && v < candidate.size(); ++v) t[v] = candidate[v] ? tol : 0.0;
  return thin_within(m, t, removed, uv_tol, min_height);
}

}  // namespace r3dm
