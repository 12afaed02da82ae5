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

// A vertex's link above this size is left alone: ear clipping is cubic in it, and such a vertex
// is rare (the last vertex inside a large flat polygon).
constexpr size_t kMaxLink = 48;

struct Work {
  WorldMesh& m;
  std::vector<Tri> t;
  std::vector<uint8_t> dead;
  // Triangles at each vertex: the input's in CSR form, those made by fills in `extra` (most
  // vertices never get any, so no allocation per vertex).
  std::vector<uint32_t> first, csr;
  std::vector<std::vector<uint32_t>> extra;
  std::vector<uint32_t> star;  // scratch: the live triangles at the vertex being looked at

  explicit Work(WorldMesh& mesh) : m(mesh), first(mesh.size() + 1, 0), extra(mesh.size()) {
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
  }
  // The live triangles at v, into `star`.
  void gather(uint32_t v) {
    star.clear();
    for (uint32_t k = first[v]; k < first[v + 1]; ++k)
      if (!dead[csr[k]]) star.push_back(csr[k]);
    for (uint32_t i : extra[v])
      if (!dead[i]) star.push_back(i);
  }
  void add(const Tri& tr) {
    t.push_back(tr);
    dead.push_back(0);
    for (uint32_t q : tr) extra[q].push_back(uint32_t(t.size() - 1));
  }
  double x(uint32_t v, uint32_t o) const { return m.x[v] - m.x[o]; }
  double y(uint32_t v, uint32_t o) const { return m.y[v] - m.y[o]; }
  P2 rel(uint32_t v, uint32_t o) const { return {x(v, o), y(v, o)}; }
  // Twice the signed area of (a, b, c), in coordinates relative to `o` (no cancellation).
  double orient(uint32_t a, uint32_t b, uint32_t c, uint32_t o) const {
    return orient2(rel(a, o), rel(b, o), rel(c, o));
  }
  double len(uint32_t a, uint32_t b, uint32_t o) const {
    const double dx = x(b, o) - x(a, o), dy = y(b, o) - y(a, o);
    return std::sqrt(dx * dx + dy * dy);
  }
};

// The link of v (the third vertices of w.star's triangles) in counter-clockwise order, or empty
// when v is not an interior manifold vertex.
std::vector<uint32_t> link_of(const Work& w, uint32_t v) {
  std::vector<std::pair<uint32_t, uint32_t>> next;  // (a, b) of each triangle (v, a, b)
  for (uint32_t i : w.star) {
    const Tri r = from(w.t[i], v);
    next.push_back({r[1], r[2]});
  }
  std::sort(next.begin(), next.end());
  for (size_t i = 1; i < next.size(); ++i)
    if (next[i].first == next[i - 1].first) return {};  // not manifold
  std::vector<uint32_t> link{next[0].first};
  for (size_t step = 0; step < next.size(); ++step) {
    auto it = std::lower_bound(next.begin(), next.end(), std::make_pair(link.back(), 0u));
    if (it == next.end() || it->first != link.back()) return {};  // open fan: on the outline
    if (it->second == link.front()) return step + 1 == next.size() ? link : std::vector<uint32_t>{};
    link.push_back(it->second);
  }
  return {};
}

// v and the other vertices of its triangles lie on one affine function of (x, y) in z, u and v.
// Checked before the link is ordered: most candidates (in a blend band) fail here.
bool flat(const Work& w, uint32_t v, double tol, double uv_tol) {
  Tri ref{};
  double area = 0;
  for (uint32_t i : w.star) {
    const Tri r = from(w.t[i], v);
    const double a = w.orient(r[0], r[1], r[2], v);
    if (!(a > 0)) return false;  // an inverted or degenerate triangle: the link may not be simple
    if (a > area) area = a, ref = r;
  }
  if (!(area > 0)) return false;
  const uint32_t a = ref[1], b = ref[2];
  const double xa = w.x(a, v), ya = w.y(a, v), xb = w.x(b, v), yb = w.y(b, v);
  auto fits = [&](auto value, double t) {
    const double fa = value(a) - value(v), fb = value(b) - value(v);
    const double gx = (fa * yb - fb * ya) / area, gy = (xa * fb - xb * fa) / area;
    for (uint32_t i : w.star)
      for (uint32_t q : w.t[i])
        if (!(std::fabs(value(v) + gx * w.x(q, v) + gy * w.y(q, v) - value(q)) <= t))
          return false;  // (NaN is not flat)
    return true;
  };
  const WorldMesh& m = w.m;
  return fits([&](uint32_t q) { return m.z[q]; }, tol) &&
         fits([&](uint32_t q) { return double(m.u[q]); }, uv_tol) &&
         fits([&](uint32_t q) { return double(m.v[q]); }, uv_tol);
}

// Ear clipping of the link polygon, best-shaped ear first; empty when some ear would be thinner
// than min_height or pass within min_height of another link vertex.
std::vector<Tri> fill(const Work& w, uint32_t o, std::vector<uint32_t> poly, double min_height) {
  std::vector<Tri> out;
  std::vector<std::pair<double, size_t>> ears;
  // No other link vertex inside the ear or within min_height of it.
  auto clear = [&](uint32_t a, uint32_t b, uint32_t c) {
    const double ab = w.len(a, b, o), bc = w.len(b, c, o), ca = w.len(c, a, o);
    for (uint32_t q : poly) {
      if (q == a || q == b || q == c) continue;
      if (!(w.orient(a, b, q, o) <= -min_height * ab || w.orient(b, c, q, o) <= -min_height * bc ||
            w.orient(c, a, q, o) <= -min_height * ca))
        return false;
    }
    return true;
  };
  // The ear's shape (lower is better), or nullopt when it is thinner than min_height.
  auto shape = [&](uint32_t a, uint32_t b, uint32_t c) -> std::optional<double> {
    const double la = w.len(a, b, o), lb = w.len(b, c, o), lc = w.len(c, a, o);
    const double area2 = w.orient(a, b, c, o);
    if (!(area2 >= min_height * std::max({la, lb, lc}))) return std::nullopt;  // (NaN too)
    return -area2 / (la * la + lb * lb + lc * lc);
  };
  while (poly.size() > 3) {
    const size_t n = poly.size();
    ears.clear();
    for (size_t i = 0; i < n; ++i)
      if (auto q = shape(poly[(i + n - 1) % n], poly[i], poly[(i + 1) % n]))
        ears.push_back({*q, i});
    std::sort(ears.begin(), ears.end());
    size_t pick = n;
    for (const auto& [q, i] : ears)
      if (clear(poly[(i + n - 1) % n], poly[i], poly[(i + 1) % n])) {
        pick = i;
        break;
      }
    if (pick == n) return {};
    out.push_back({poly[(pick + n - 1) % n], poly[pick], poly[(pick + 1) % n]});
    poly.erase(poly.begin() + long(pick));
  }
  if (!shape(poly[2], poly[0], poly[1])) return {};
  out.push_back({poly[2], poly[0], poly[1]});  // (the last ear, as the loop would list it)
  return out;
}

}  // namespace

FlatMergeStats merge_flat(WorldMesh& m, const std::vector<uint8_t>& candidate,
                          std::vector<uint8_t>& removed, double tol, double uv_tol,
                          double min_height) {
  FlatMergeStats st;
  removed.assign(m.size(), 0);
  Work w(m);
  for (uint32_t v = 0; v < m.size() && v < candidate.size(); ++v) {
    if (!candidate[v]) continue;
    w.gather(v);
    if (w.star.size() < 3 || w.star.size() > kMaxLink || !flat(w, v, tol, uv_tol)) continue;
    const std::vector<uint32_t> link = link_of(w, v);
    if (link.empty()) continue;
    const std::vector<Tri> filled = fill(w, v, link, min_height);
    if (filled.empty()) continue;
    for (uint32_t i : w.star) w.dead[i] = 1;
    for (const Tri& tr : filled) w.add(tr);
    removed[v] = 1;
    ++st.removed;
  }
  m.tri.clear();
  for (size_t i = 0; i < w.t.size(); ++i)
    if (!w.dead[i]) m.tri.insert(m.tri.end(), w.t[i].begin(), w.t[i].end());
  return st;
}

}  // namespace r3dm
