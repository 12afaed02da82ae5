#include "runtime/kernels/flat_merge.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

#include "runtime/kernels/geom2.h"

namespace r3dm {
namespace {

using Tri = std::array<uint32_t, 3>;

// The triangle's corners starting at v (one of them), in the same (counter-clockwise) order.
Tri from(const Tri& t, uint32_t v) {
  const int k = t[0] == v ? 0 : t[1] == v ? 1 : 2;
  return {v, t[(k + 1) % 3], t[(k + 2) % 3]};
}

double len(const P2& a, const P2& b) {
  const double dx = b[0] - a[0], dy = b[1] - a[1];
  return std::sqrt(dx * dx + dy * dy);
}

// A vertex's link above this size is left alone: ear clipping is cubic in it, and such a vertex
// is rare (the last vertex inside a large flat polygon).
constexpr size_t kMaxLink = 48;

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
  // Scratch of the vertex being looked at (no allocation per vertex): its link's triangles as
  // (a, b, triangle), and its link vertices relative to it, by position in the link.
  std::vector<std::array<uint32_t, 3>> next;
  std::vector<P2> at;

  explicit Work(WorldMesh& mesh)
      : m(mesh), first(mesh.size() + 1, 0), ends(mesh.size(), {kNone, kNone}) {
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
  double x(uint32_t v, uint32_t o) const { return m.x[v] - m.x[o]; }
  double y(uint32_t v, uint32_t o) const { return m.y[v] - m.y[o]; }
  P2 rel(uint32_t v, uint32_t o) const { return {x(v, o), y(v, o)}; }
  // Twice the signed area of (a, b, c), in coordinates relative to `o` (no cancellation).
  double orient(uint32_t a, uint32_t b, uint32_t c, uint32_t o) const {
    return orient2(rel(a, o), rel(b, o), rel(c, o));
  }
  double len(uint32_t a, uint32_t b, uint32_t o) const { return r3dm::len(rel(a, o), rel(b, o)); }
};

// The link of v (the third vertices of w.star's triangles) in counter-clockwise order into
// `link`, with tris[i] the star triangle (v, link[i], link[i + 1]); false when v is not an
// interior manifold vertex. Fills w.at with the link's positions relative to v.
bool link_of(Work& w, uint32_t v, std::vector<uint32_t>& link, std::vector<uint32_t>& tris) {
  std::vector<std::array<uint32_t, 3>>& next = w.next;  // (a, b, triangle) of each (v, a, b)
  next.clear();
  for (uint32_t i : w.star) {
    const Tri r = from(w.t[i], v);
    next.push_back({r[1], r[2], i});
  }
  // (A star has at most kMaxLink triangles: linear searches beat sorting them.)
  const size_t n = next.size();
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j)
      if (next[i][0] == next[j][0]) return false;  // not manifold
  // The walk starts at the smallest first corner, as it did when `next` was sorted.
  size_t start = 0;
  for (size_t i = 1; i < n; ++i)
    if (next[i][0] < next[start][0]) start = i;
  link.assign(1, next[start][0]);
  tris.clear();
  for (size_t step = 0; step < n; ++step) {
    size_t k = 0;
    while (k < n && next[k][0] != link.back()) ++k;
    if (k == n) return false;  // open fan: on the outline
    tris.push_back(next[k][2]);
    if (next[k][1] == link.front()) {
      if (step + 1 != n) return false;
      w.at.clear();
      for (uint32_t q : link) w.at.push_back(w.rel(q, v));
      return true;
    }
    link.push_back(next[k][1]);
  }
  return false;
}

// How far v and the other vertices of its triangles lie from one affine function of (x, y) in z
// (the largest residual), when within `tol`, and in u and v within `uv_tol`; nullopt otherwise.
// Any fill of such a star moves the surface by at most twice that residual, since both the old
// and the new triangles interpolate values that close to the one plane. For a star that passed
// ccw_star (the plane is taken from its largest triangle).
std::optional<double> flat(const Work& w, uint32_t v, double tol, double uv_tol) {
  Tri ref{};
  double area = 0;
  for (uint32_t i : w.star) {
    const Tri r = from(w.t[i], v);
    if (const double a = w.orient(r[0], r[1], r[2], v); a > area) area = a, ref = r;
  }
  if (!(area > 0)) return std::nullopt;
  const uint32_t a = ref[1], b = ref[2];
  const double xa = w.x(a, v), ya = w.y(a, v), xb = w.x(b, v), yb = w.y(b, v);
  auto residual = [&](auto value, double t) {
    const double fa = value(a) - value(v), fb = value(b) - value(v);
    const double gx = (fa * yb - fb * ya) / area, gy = (xa * fb - xb * fa) / area;
    double worst = 0;
    for (uint32_t i : w.star)
      for (uint32_t q : w.t[i]) {
        const double r = std::fabs(value(v) + gx * w.x(q, v) + gy * w.y(q, v) - value(q));
        if (!(r <= t)) return -1.0;  // (NaN is not flat)
        worst = std::max(worst, r);
      }
    return worst;
  };
  const WorldMesh& m = w.m;
  const double rz = residual([&](uint32_t q) { return m.z[q]; }, tol);
  if (rz < 0 || residual([&](uint32_t q) { return double(m.u[q]); }, uv_tol) < 0 ||
      residual([&](uint32_t q) { return double(m.v[q]); }, uv_tol) < 0)
    return std::nullopt;
  return rz;
}

// A triangle by the positions of its corners in v's link.
using PTri = std::array<uint32_t, 3>;

// Ear clipping of the polygon `poly` (positions into the link, `at` their coordinates relative
// to v), best-shaped ear first, into `out`; false when some ear would be thinner than min_height
// or pass within min_height of another polygon vertex. poly.size() <= kMaxLink.
bool fill(const std::vector<P2>& at, const uint32_t* first, size_t count, double min_height,
          std::vector<PTri>& out) {
  std::array<uint32_t, kMaxLink + 1> poly;
  std::copy(first, first + count, poly.begin());
  size_t n = count;
  // No other polygon vertex inside the ear or within min_height of it.
  auto clear = [&](uint32_t a, uint32_t b, uint32_t c) {
    const double ab = len(at[a], at[b]), bc = len(at[b], at[c]), ca = len(at[c], at[a]);
    for (size_t k = 0; k < n; ++k) {
      const uint32_t q = poly[k];
      if (q == a || q == b || q == c) continue;
      if (!(orient2(at[a], at[b], at[q]) <= -min_height * ab ||
            orient2(at[b], at[c], at[q]) <= -min_height * bc ||
            orient2(at[c], at[a], at[q]) <= -min_height * ca))
        return false;
    }
    return true;
  };
  // The ear's shape (lower is better), or NaN when it is thinner than min_height.
  auto shape = [&](uint32_t a, uint32_t b, uint32_t c) {
    const double la = len(at[a], at[b]), lb = len(at[b], at[c]), lc = len(at[c], at[a]);
    const double area2 = orient2(at[a], at[b], at[c]);
    if (!(area2 >= min_height * std::max({la, lb, lc}))) return std::nan("");  // (NaN too)
    return -area2 / (la * la + lb * lb + lc * lc);
  };
  // Each ear's shape, kept up to date: removing an ear changes only its two neighbours'. And
  // whether an ear is known to be clear: an ear whose triangle is unchanged stays clear as the
  // polygon loses vertices, so only the two neighbours of a clipped ear are looked at again.
  std::array<double, kMaxLink + 1> q;
  std::array<uint8_t, kMaxLink + 1> known_clear{};
  auto ear = [&](size_t i) { return shape(poly[(i + n - 1) % n], poly[i], poly[(i + 1) % n]); };
  for (size_t i = 0; i < n; ++i) q[i] = ear(i);
  std::array<uint8_t, kMaxLink + 1> tried;
  while (n > 3) {
    // The best clear ear: the first clear one in (shape, position) order.
    std::fill(tried.begin(), tried.begin() + long(n), uint8_t(0));
    size_t pick = n;
    for (;;) {
      size_t best = n;
      for (size_t i = 0; i < n; ++i)
        if (!tried[i] && !std::isnan(q[i]) && (best == n || q[i] < q[best])) best = i;
      if (best == n) break;
      tried[best] = 1;
      if (!known_clear[best] && clear(poly[(best + n - 1) % n], poly[best], poly[(best + 1) % n]))
        known_clear[best] = 1;
      if (known_clear[best]) {
        pick = best;
        break;
      }
    }
    if (pick == n) return false;
    out.push_back({poly[(pick + n - 1) % n], poly[pick], poly[(pick + 1) % n]});
    std::copy(poly.begin() + long(pick) + 1, poly.begin() + long(n), poly.begin() + long(pick));
    std::copy(q.begin() + long(pick) + 1, q.begin() + long(n), q.begin() + long(pick));
    std::copy(known_clear.begin() + long(pick) + 1, known_clear.begin() + long(n),
              known_clear.begin() + long(pick));
    --n;
    q[(pick + n - 1) % n] = ear((pick + n - 1) % n);
    q[pick % n] = ear(pick % n);
    known_clear[(pick + n - 1) % n] = known_clear[pick % n] = 0;
  }
  if (std::isnan(shape(poly[2], poly[0], poly[1]))) return false;
  out.push_back({poly[2], poly[0], poly[1]});  // (the last ear, as the loop would list it)
  return true;
}

// v's star triangles all counter-clockwise (an inverted or degenerate one: the link may not be
// simple, and no fill of it is safe).
bool ccw_star(const Work& w, uint32_t v) {
  for (uint32_t i : w.star) {
    const Tri r = from(w.t[i], v);
    if (!(w.orient(r[0], r[1], r[2], v) > 0)) return false;
  }
  return true;
}

// How far a fill of v's hole lies from v's star, per star triangle tris[i]: the largest
// difference in z (dz) and in texture coordinates (duv) over it. Both surfaces are linear on the
// cells their edges cut each other into, so the largest difference is at a cell corner: v itself,
// a link vertex (where the two agree), or a point where a spoke (v, link[k]) crosses a new edge.
// False when v lies in none of the new triangles (a numerical failure).
bool deviation(const Work& w, uint32_t v, const std::vector<uint32_t>& link,
               const std::vector<PTri>& fill, std::vector<double>& dz, std::vector<double>& duv) {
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
        const double o2 = orient2(at[ia], at[ib], at[k]), o3 = orient2(o, at[k], at[ia]),
                     o4 = orient2(o, at[k], at[ib]);
        if (!((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) ||
            !((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0)))
          continue;
        const double s = o1 / (o1 - o2), r = o3 / (o3 - o4);  // along the spoke, the new edge
        const double d = std::fabs(lerp(s, m.z[v], m.z[L]) - lerp(r, m.z[a], m.z[b]));
        const double du = std::max(std::fabs(lerp(s, m.u[v], m.u[L]) - lerp(r, m.u[a], m.u[b])),
                                   std::fabs(lerp(s, m.v[v], m.v[L]) - lerp(r, m.v[a], m.v[b])));
        for (size_t i : {(k + n - 1) % n, k})  // the spoke's two triangles
          dz[i] = std::max(dz[i], d), duv[i] = std::max(duv[i], du);
      }
    }
  return true;
}

// Whether the interiors of two counter-clockwise triangles meet (no separating edge; touching
// along an edge or at a corner, within 1e-9 m, is not meeting).
bool overlap(const Work& w, uint32_t o, const Tri& A, const Tri& B) {
  // Boxes apart: some edge of one separates them too (two convex polygons apart have a
  // separating line along an edge), so this only saves the work.
  auto box = [&](const Tri& T) {
    std::array<double, 4> b{1e300, 1e300, -1e300, -1e300};
    for (uint32_t q : T) {
      const double x = w.x(q, o), y = w.y(q, o);
      b = {std::min(b[0], x), std::min(b[1], y), std::max(b[2], x), std::max(b[3], y)};
    }
    return b;
  };
  const std::array<double, 4> a = box(A), b = box(B);
  if (a[2] < b[0] || b[2] < a[0] || a[3] < b[1] || b[3] < a[1]) return false;
  auto separates = [&](const Tri& P, const Tri& Q) {
    for (size_t k = 0; k < 3; ++k) {
      const uint32_t p = P[k], q = P[(k + 1) % 3];
      const double most =
          std::max({w.orient(p, q, Q[0], o), w.orient(p, q, Q[1], o), w.orient(p, q, Q[2], o)});
      if (most <= 0 || most <= 1e-9 * w.len(p, q, o)) return true;  // (the length when needed)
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
std::vector<std::array<size_t, 2>> cuts_of(const Work& w, uint32_t v,
                                           const std::vector<uint32_t>& link,
                                           const std::vector<uint32_t>& tris) {
  const size_t n = link.size();
  auto differs = [&](size_t k) { return w.tol[tris[(k + n - 1) % n]] != w.tol[tris[k]]; };
  std::vector<std::array<size_t, 3>> lines;  // (not a tolerance cut, i, j)
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 2; j < n && (i > 0 || j + 1 < n); ++j) {
      const uint32_t a = link[i], b = link[j];
      const P2 pa = w.rel(a, v), pb = w.rel(b, v);
      if (pa[0] * pb[0] + pa[1] * pb[1] < 0 &&
          std::fabs(w.orient(a, b, v, v)) <= 1e-6 * w.len(a, b, v))
        lines.push_back({differs(i) && differs(j) ? 0u : 1u, i, j});
    }
  std::sort(lines.begin(), lines.end());
  if (lines.size() > 2) lines.resize(2);
  std::vector<std::array<size_t, 2>> out;
  for (const auto& l : lines) out.push_back({l[1], l[2]});
  out.push_back({0, 0});
  return out;
}

// The fill for one cut (cuts_of), by link positions, into `out`; false when ear clipping fails
// on either side.
bool fill_cut(const Work& w, size_t n, std::array<size_t, 2> c, double min_height,
              std::vector<PTri>& out) {
  out.clear();
  std::array<uint32_t, 2 * kMaxLink> pos;
  for (size_t k = 0; k < n; ++k) pos[k] = pos[n + k] = uint32_t(k);
  if (c[0] == c[1]) return fill(w.at, pos.data(), n, min_height, out);
  // link[c0..c1], then link[c1..n) and link[0..c0]: positions c1 .. n + c0 of the doubled list.
  return fill(w.at, pos.data() + c[0], c[1] - c[0] + 1, min_height, out) &&
         fill(w.at, pos.data() + c[1], n - c[1] + c[0] + 1, min_height, out);
}

// A quick necessary test before any fill: every fill puts v's position at a weighted mean of
// its neighbours, so v's own value outside their range by more than the room left is rejected.
bool room_for(const Work& w, uint32_t v, double room, double uv_tol) {
  const WorldMesh& m = w.m;
  double lo = 1e300, hi = -1e300, ulo = 1e300, uhi = -1e300, vlo = 1e300, vhi = -1e300;
  for (uint32_t i : w.star)
    for (uint32_t q : w.t[i]) {
      if (q == v) continue;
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
  std::vector<uint32_t> link, tris;
  std::vector<double> dz, duv;
  std::vector<PTri> fp;  // a fill, by link positions
  std::vector<Tri> f;    // the same, by vertex
  for (uint32_t v = 0; v < m.size(); ++v) {
    if (!(tol_of(v) > 0)) continue;
    w.gather(v);
    if (w.star.size() < 3 || w.star.size() > kMaxLink || !ccw_star(w, v)) continue;
    double room = 0, least = 1e300;  // the most and the least error a star triangle can take
    for (uint32_t i : w.star)
      room = std::max(room, w.tol[i] - w.err[i]), least = std::min(least, w.tol[i] - w.err[i]);
    if (!(room > 0)) continue;
    // A star flat within half the least room needs no cut and no deviation computed (flat()).
    const std::optional<double> planar = flat(w, v, 0.5 * least, 0.5 * uv_tol);
    if (!planar && (room < kExact || !room_for(w, v, room, uv_tol))) continue;
    if (!link_of(w, v, link, tris)) continue;
    std::vector<std::array<size_t, 2>> cuts{{0, 0}};
    if (!planar) cuts = cuts_of(w, v, link, tris);
    for (const std::array<size_t, 2>& cut : cuts) {
      if (!fill_cut(w, link.size(), cut, min_height, fp)) continue;
      if (planar)
        dz.assign(link.size(), 2 * *planar), duv.assign(link.size(), 0);
      else if (!deviation(w, v, link, fp, dz, duv))
        continue;
      bool ok = true;
      for (size_t k = 0; k < link.size() && ok; ++k)
        ok = w.err[tris[k]] + dz[k] <= w.tol[tris[k]] && duv[k] <= uv_tol;  // (false for NaN)
      if (!ok) continue;
      f.clear();
      for (const PTri& t : fp) f.push_back({link[t[0]], link[t[1]], link[t[2]]});
      std::vector<std::array<double, 2>> props;  // (tolerance, error) of each new triangle
      double tlo = 1e300, thi = 0, elo = 1e300, ehi = 0;
      for (size_t k = 0; k < link.size(); ++k) {
        tlo = std::min(tlo, w.tol[tris[k]]), thi = std::max(thi, w.tol[tris[k]]);
        elo = std::min(elo, w.err[tris[k]] + dz[k]), ehi = std::max(ehi, w.err[tris[k]] + dz[k]);
      }
      // (One tolerance and errors within 1e-9 of each other: which overlaps which cannot matter.)
      if (tlo == thi && ehi - elo <= 1e-9) props.assign(f.size(), {tlo, ehi});
      for (size_t j = props.size(); j < f.size(); ++j) {
        // The smallest tolerance and the largest error of the old triangles it overlaps (all of
        // them when none is found: a numerical corner case).
        std::array<double, 2> p{1e300, 0};
        for (bool all : {false, true}) {
          for (size_t k = 0; k < link.size(); ++k)
            if (all || overlap(w, v, f[j], from(w.t[tris[k]], v)))
              p = {std::min(p[0], w.tol[tris[k]]), std::max(p[1], w.err[tris[k]] + dz[k])};
          if (p[0] != 1e300) break;
        }
        props.push_back(p);
      }
      for (uint32_t i : w.star) w.dead[i] = 1;
      for (size_t k = 0; k < f.size(); ++k) w.add(f[k], props[k][0], props[k][1]);
      removed[v] = 1;
      ++st.removed;
      break;
    }
  }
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
