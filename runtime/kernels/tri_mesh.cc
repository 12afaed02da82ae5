#include "runtime/kernels/tri_mesh.h"

#include <algorithm>
#include <cmath>

namespace r3dm {

TriMesh::TriMesh(WorldMesh& m) : m_(m) {
  const size_t nt = m.tri.size() / 3;
  t_.resize(nt);
  vt_.assign(m.size(), -1);
  // Twin half-edges: each edge's half-edges bucketed by its smaller vertex (a counting sort, in
  // half-edge order), each bucket sorted by the larger vertex; equal neighbours in a bucket are
  // paired in that order, as a sort of all edges by (vertex pair, half-edge) would pair them.
  std::vector<uint32_t> start(m.size() + 1, 0);
  for (size_t e = 0; e < 3 * nt; ++e) {
    const uint32_t a = m.tri[e], b = m.tri[e % 3 == 2 ? e - 2 : e + 1];
    ++start[std::min(a, b) + 1];
  }
  for (size_t v = 0; v < m.size(); ++v) start[v + 1] += start[v];
  std::vector<std::pair<uint32_t, uint32_t>> bucket(3 * nt);  // (larger vertex, half-edge)
  std::vector<uint32_t> at(start.begin(), start.end() - 1);
  for (size_t t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = m.tri[3 * t + size_t(k)], b = m.tri[3 * t + size_t((k + 1) % 3)];
      t_[t].v[size_t(k)] = a, t_[t].n[size_t(k)] = -1;
      vt_[a] = int32_t(t);
      bucket[at[std::min(a, b)]++] = {std::max(a, b), uint32_t(3 * t + size_t(k))};
    }
  for (size_t v = 0; v < m.size(); ++v) {
    auto* first = bucket.data() + start[v];
    auto* last = bucket.data() + start[v + 1];
    std::sort(first, last);
    for (auto* i = first; i + 1 < last; ++i)
      if (i[0].first == i[1].first) {
        const uint32_t e = i[0].second, f = i[1].second;
        t_[e / 3].n[e % 3] = int32_t(f / 3), t_[f / 3].n[f % 3] = int32_t(e / 3);
        ++i;
      }
  }
}

void TriMesh::finish() {
  m_.tri.resize(3 * t_.size());
  for (size_t t = 0; t < t_.size(); ++t)
    for (size_t k = 0; k < 3; ++k) m_.tri[3 * t + k] = t_[t].v[k];
}

std::vector<std::pair<int32_t, int>> TriMesh::boundary_edges() const {
  std::vector<std::pair<int32_t, int>> out;
  for (size_t t = 0; t < t_.size(); ++t)
    for (int k = 0; k < 3; ++k)
      if (t_[t].n[size_t(k)] < 0) out.push_back({int32_t(t), k});
  return out;
}

void TriMesh::set(int32_t t, const Tri& tr) {
  t_[size_t(t)] = tr;
  for (uint32_t v : tr.v) vt_[v] = t;
  last_ = t;
}
int32_t TriMesh::add(const Tri& tr) {
  t_.push_back(tr);
  const int32_t id = int32_t(t_.size() - 1);
  for (uint32_t v : tr.v) vt_[v] = id;
  return id;
}
void TriMesh::relink(int32_t t, int32_t from, int32_t to) {
  if (t < 0) return;
  for (int32_t& x : t_[size_t(t)].n)
    if (x == from) x = to;
}

double TriMesh::edge_param(int32_t t, int k, const P2& p) const {
  const Tri& T = t_[size_t(t)];
  const P2 pa = pt(T.v[size_t(k)]), pb = pt(T.v[size_t((k + 1) % 3)]);
  const P2 lo = lex_less2(pb, pa) ? pb : pa, hi = lex_less2(pb, pa) ? pa : pb;
  return ((p[0] - lo[0]) * (hi[0] - lo[0]) + (p[1] - lo[1]) * (hi[1] - lo[1])) /
         ((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]));
}

uint32_t TriMesh::split_edge(int32_t t, int k, double s) {
  const Tri T = t_[size_t(t)];
  const uint32_t a = T.v[size_t(k)], b = T.v[size_t((k + 1) % 3)], c = T.v[size_t((k + 2) % 3)];
  const uint32_t lo = lex_less2(pt(b), pt(a)) ? b : a, hi = lo == a ? b : a;
  auto lerp = [s](double p, double q) { return p + s * (q - p); };
  auto lerpf = [s](float p, float q) { return float(double(p) + s * (double(q) - double(p))); };
  const uint32_t p =
      m_.add(lerp(m_.x[lo], m_.x[hi]), lerp(m_.y[lo], m_.y[hi]), lerp(m_.z[lo], m_.z[hi]),
             lerpf(m_.u[lo], m_.u[hi]), lerpf(m_.v[lo], m_.v[hi]));
  vt_.push_back(t);
  const int32_t ta = T.n[size_t((k + 2) % 3)], tb = T.n[size_t((k + 1) % 3)], u = T.n[size_t(k)];
  const int32_t t1 = int32_t(t_.size());
  if (u < 0) {
    set(t, {{a, p, c}, {-1, t1, ta}});
    add({{p, b, c}, {-1, tb, t}});
    relink(tb, t, t1);
    return p;
  }
  const Tri U = t_[size_t(u)];
  size_t m = 0;
  while (!(U.v[m] == b && U.v[(m + 1) % 3] == a)) ++m;
  const uint32_t d = U.v[(m + 2) % 3];
  const int32_t ua = U.n[(m + 1) % 3], ub = U.n[(m + 2) % 3], u1 = t1 + 1;
  set(t, {{a, p, c}, {u1, t1, ta}});
  add({{p, b, c}, {u, tb, t}});
  set(u, {{b, p, d}, {t1, u1, ub}});
  add({{p, a, d}, {t, ua, u}});
  relink(tb, t, t1);
  relink(ua, u, u1);
  return p;
}

std::vector<uint32_t> TriMesh::split_boundary_edge(int32_t t, int k, const std::vector<double>& s) {
  const Tri T = t_[size_t(t)];
  const uint32_t a = T.v[size_t(k)], b = T.v[size_t((k + 1) % 3)], c = T.v[size_t((k + 2) % 3)];
  const bool forward = !lex_less2(pt(b), pt(a));  // parameters run from a to b
  const uint32_t lo = forward ? a : b, hi = forward ? b : a;
  std::vector<uint32_t> made;
  for (double q : s) {
    auto lerp = [q](double x, double y) { return x + q * (y - x); };
    auto lerpf = [q](float x, float y) { return float(double(x) + q * (double(y) - double(x))); };
    made.push_back(m_.add(lerp(m_.x[lo], m_.x[hi]), lerp(m_.y[lo], m_.y[hi]),
                          lerp(m_.z[lo], m_.z[hi]), lerpf(m_.u[lo], m_.u[hi]),
                          lerpf(m_.v[lo], m_.v[hi])));
    vt_.push_back(t);
  }
  std::vector<uint32_t> chain = made;  // from a to b
  if (!forward) std::reverse(chain.begin(), chain.end());
  chain.insert(chain.begin(), a);
  chain.push_back(b);
  const int32_t ta = T.n[size_t((k + 2) % 3)], tb = T.n[size_t((k + 1) % 3)];
  const size_t pieces = chain.size() - 1;
  const int32_t first_new = int32_t(t_.size());
  auto id = [&](size_t i) { return i == 0 ? t : first_new + int32_t(i) - 1; };
  for (size_t i = 0; i < pieces; ++i) {
    const int32_t prev = i == 0 ? ta : id(i - 1), next = i + 1 == pieces ? tb : id(i + 1);
    const Tri tr{{chain[i], chain[i + 1], c}, {-1, next, prev}};
    if (i == 0)
      set(t, tr);
    else
      add(tr);
  }
  relink(tb, t, id(pieces - 1));
  return made;
}

uint32_t TriMesh::split_triangle(int32_t t, const P2& p) {
  const Tri T = t_[size_t(t)];
  const uint32_t a = T.v[0], b = T.v[1], c = T.v[2];
  const double w0 = orient2(pt(b), pt(c), p), w1 = orient2(pt(c), pt(a), p);
  const double w2 = orient2(pt(a), pt(b), p), sum = w0 + w1 + w2;
  const double l0 = w0 / sum, l1 = w1 / sum, l2 = 1 - l0 - l1;
  const uint32_t n = m_.add(p[0], p[1], l0 * m_.z[a] + l1 * m_.z[b] + l2 * m_.z[c],
                            float(l0 * m_.u[a] + l1 * m_.u[b] + l2 * m_.u[c]),
                            float(l0 * m_.v[a] + l1 * m_.v[b] + l2 * m_.v[c]));
  vt_.push_back(t);
  const int32_t t1 = int32_t(t_.size()), t2 = t1 + 1;
  set(t, {{a, b, n}, {T.n[0], t1, t2}});
  add({{b, c, n}, {T.n[1], t2, t}});
  add({{c, a, n}, {T.n[2], t, t1}});
  relink(T.n[1], t, t1);
  relink(T.n[2], t, t2);
  return n;
}

TriMesh::Location TriMesh::classify(int32_t t, const P2& p, double snap) const {
  const Tri& T = t_[size_t(t)];
  Location l;
  l.tri = t;
  double best = snap;
  for (int i = 0; i < 3; ++i) {
    const P2 q = pt(T.v[size_t(i)]);
    const double d = std::hypot(p[0] - q[0], p[1] - q[1]);
    if (d < best) best = d, l.vertex = i;
  }
  if (l.vertex >= 0) return l;
  best = snap;
  for (int k = 0; k < 3; ++k) {
    const P2 a = pt(T.v[size_t(k)]), b = pt(T.v[size_t((k + 1) % 3)]);
    const double d = std::fabs(orient2(a, b, p)) / std::hypot(b[0] - a[0], b[1] - a[1]);
    if (d < best) best = d, l.edge = k;
  }
  return l;
}

TriMesh::Location TriMesh::locate(const P2& p, double snap) {
  int32_t t = last_ < int32_t(t_.size()) ? last_ : 0;
  for (size_t step = 0; step < 4 * t_.size() + 16; ++step) {
    const Tri& T = t_[size_t(t)];
    int32_t next = -2;
    for (uint32_t j = 0; j < 3 && next == -2; ++j) {
      const size_t k = (turn_ + j) % 3;
      const P2 a = pt(T.v[k]), b = pt(T.v[(k + 1) % 3]);
      const double o = orient2(a, b, p);
      if (o >= 0) continue;
      if (T.n[k] >= 0)
        next = T.n[k];
      else if (-o / std::hypot(b[0] - a[0], b[1] - a[1]) >= snap)
        return {};  // outside
    }
    ++turn_;
    if (next == -2) return last_ = t, classify(t, p, snap);
    t = next;
  }
  for (size_t u = 0; u < t_.size(); ++u) {  // the walk did not settle: scan
    bool in = true;
    for (size_t k = 0; k < 3 && in; ++k) {
      const P2 a = pt(t_[u].v[k]), b = pt(t_[u].v[(k + 1) % 3]);
      in = orient2(a, b, p) >= -snap * std::hypot(b[0] - a[0], b[1] - a[1]);
    }
    if (in) return classify(int32_t(u), p, snap);
  }
  return {};
}

namespace {

// > 0 when d lies inside the circle through the counter-clockwise a, b, c (relative to d).
double in_circle(const P2& a, const P2& b, const P2& c, const P2& d) {
  const double ax = a[0] - d[0], ay = a[1] - d[1], bx = b[0] - d[0], by = b[1] - d[1];
  const double cx = c[0] - d[0], cy = c[1] - d[1];
  return (ax * ax + ay * ay) * (bx * cy - cx * by) - (bx * bx + by * by) * (ax * cy - cx * ay) +
         (cx * cx + cy * cy) * (ax * by - bx * ay);
}

}  // namespace

void TriMesh::legalize(uint32_t p, double max_dz, int limit) {
  std::vector<std::pair<int32_t, int>> todo;  // (triangle, p's index in it)
  incident(p, todo);
  auto uv_affine = [&](uint32_t a, uint32_t b, uint32_t c, uint32_t d) {
    const P2 pa = pt(a), pb = pt(b), pc = pt(c), pd = pt(d);
    const double det = orient2(pa, pb, pc);
    if (!(det > 0)) return false;
    const double l1 = orient2(pd, pc, pa) / det, l2 = orient2(pd, pa, pb) / det;
    const double l0 = 1 - l1 - l2;  // barycentric of d in (a, b, c)
    return std::fabs(l0 * m_.u[a] + l1 * m_.u[b] + l2 * m_.u[c] - m_.u[d]) <= 1e-6 &&
           std::fabs(l0 * m_.v[a] + l1 * m_.v[b] + l2 * m_.v[c] - m_.v[d]) <= 1e-6;
  };
  while (!todo.empty() && limit > 0) {
    const auto [t, i] = todo.back();
    todo.pop_back();
    const Tri T = t_[size_t(t)];
    if (T.v[size_t(i)] != p) continue;  // (reshaped by an earlier flip)
    const int e = (i + 1) % 3;
    const uint32_t a = T.v[size_t(e)], b = T.v[size_t((e + 1) % 3)];
    const int32_t u = T.n[size_t(e)];
    if (u < 0) continue;
    const Tri U = t_[size_t(u)];
    size_t m = 0;
    while (m < 3 && !(U.v[m] == b && U.v[(m + 1) % 3] == a)) ++m;
    if (m == 3) continue;
    const uint32_t d = U.v[(m + 2) % 3];
    const double scale = std::max({std::fabs(pt(a)[0] - pt(d)[0]), std::fabs(pt(a)[1] - pt(d)[1]),
                                   std::fabs(pt(p)[0] - pt(d)[0]), std::fabs(pt(p)[1] - pt(d)[1])});
    if (!(in_circle(pt(a), pt(b), pt(p), pt(d)) > 1e-9 * scale * scale * scale * scale)) continue;
    if (!(orient2(pt(p), pt(a), pt(d)) > 0 && orient2(pt(d), pt(b), pt(p)) > 0 &&
          orient2(pt(b), pt(a), pt(d)) > 0))
      continue;
    if (!uv_affine(a, b, p, d)) continue;
    {  // the surface change: along ab and along pd where they cross
      const double o1 = orient2(pt(p), pt(d), pt(a)), o2 = orient2(pt(p), pt(d), pt(b));
      const double o3 = orient2(pt(a), pt(b), pt(p)), o4 = orient2(pt(a), pt(b), pt(d));
      const double s = o1 / (o1 - o2), r = o3 / (o3 - o4);
      const double z_ab = m_.z[a] + s * (m_.z[b] - m_.z[a]),
                   z_pd = m_.z[p] + r * (m_.z[d] - m_.z[p]);
      if (!(std::fabs(z_ab - z_pd) <= max_dz)) continue;
    }
    const int32_t tpa = T.n[size_t(i)], tbp = T.n[size_t((i + 2) % 3)];
    const int32_t uad = U.n[(m + 1) % 3], udb = U.n[(m + 2) % 3];
    set(t, {{p, a, d}, {tpa, uad, u}});
    set(u, {{d, b, p}, {udb, tbp, t}});
    relink(uad, u, t);
    relink(tbp, t, u);
    --limit;
    todo.push_back({t, 0});
    todo.push_back({u, 2});
  }
}

void TriMesh::incident(uint32_t w, std::vector<std::pair<int32_t, int>>& out) const {
  out.clear();
  const int32_t start = vt_[w];
  if (start < 0) return;
  auto index = [&](int32_t t) {
    for (int i = 0; i < 3; ++i)
      if (t_[size_t(t)].v[size_t(i)] == w) return i;
    return -1;
  };
  int32_t t = start;
  do {  // counter-clockwise: across edge (v[i+2], w)
    const int i = index(t);
    out.push_back({t, i});
    t = t_[size_t(t)].n[size_t((i + 2) % 3)];
  } while (t >= 0 && t != start && out.size() <= t_.size());
  if (t == start) return;
  t = t_[size_t(start)].n[size_t(index(start))];  // clockwise from start: across (w, v[i+1])
  while (t >= 0 && out.size() <= t_.size()) {
    const int i = index(t);
    out.push_back({t, i});
    t = t_[size_t(t)].n[size_t(i)];
  }
}

}  // namespace r3dm
