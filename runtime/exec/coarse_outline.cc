#include "runtime/exec/coarse_outline.h"

#include <algorithm>
#include <cmath>

#include "runtime/bounds.h"
#include "runtime/kernels/geom2.h"

namespace r3dm::exec {

BoxGrid::Box mesh_box(const WorldMesh& m) {
  Bounds2 b;
  for (size_t v = 0; v < m.size(); ++v) b.add(m.x[v], m.y[v]);
  return b.box();
}

std::vector<uint32_t> outline_half_edges(const WorldMesh& m) {
  std::vector<std::pair<uint64_t, uint32_t>> edges;  // (undirected key, half-edge)
  edges.reserve(m.tri.size());
  for (size_t i = 0; i < m.tri.size(); ++i) {
    const uint32_t a = m.tri[i], b = m.tri[i / 3 * 3 + (i % 3 + 1) % 3];
    edges.push_back({uint64_t(std::min(a, b)) << 32 | std::max(a, b), uint32_t(i)});
  }
  std::sort(edges.begin(), edges.end());
  std::vector<uint32_t> outline;
  for (size_t i = 0; i < edges.size(); ++i)
    if ((i == 0 || edges[i - 1].first != edges[i].first) &&
        (i + 1 == edges.size() || edges[i + 1].first != edges[i].first))
      outline.push_back(edges[i].second);
  return outline;
}

void outline_profile(const WorldMesh& m, const std::vector<std::array<double, 4>>& bounds,
                     double spacing, std::vector<OutlineExit>& out) {
  const BoxGrid grid(bounds, mesh_box(m));
  std::vector<uint32_t> near;
  for (const uint32_t h : outline_half_edges(m)) {
    uint32_t a = m.tri[h], b = m.tri[h / 3 * 3 + (h % 3 + 1) % 3];
    if (std::make_pair(m.x[b], m.y[b]) < std::make_pair(m.x[a], m.y[a])) std::swap(a, b);
    const P2 pa{m.x[a], m.y[a]}, pb{m.x[b], m.y[b]};
    const double len = std::hypot(pb[0] - pa[0], pb[1] - pa[1]);
    if (!(len > spacing)) continue;
    const BoxGrid::Box eb{std::min(pa[0], pb[0]), std::min(pa[1], pb[1]), std::max(pa[0], pb[0]),
                          std::max(pa[1], pb[1])};
    grid.query(eb, near);
    bool any = false;
    for (size_t k = 0; k < near.size() && !any; ++k) {
      const std::array<double, 4>& bb = bounds[near[k]];
      any = eb[2] >= bb[0] && eb[0] <= bb[2] && eb[3] >= bb[1] && eb[1] <= bb[3];
    }
    if (!any) continue;
    const int n = int(std::min(std::ceil(len / spacing), 4096.0));
    for (int j = 0; j <= n; ++j) {
      const double f = double(j) / double(n);
      out.push_back({{pa[0] + f * (pb[0] - pa[0]), pa[1] + f * (pb[1] - pa[1])}, a, b, f});
    }
  }
}

void simplify_profile(const std::vector<OutlineExit>& pts, const std::vector<double>& z, size_t lo,
                      size_t hi, double tol, std::vector<P2>& out) {
  std::vector<std::array<size_t, 2>> todo{{lo, hi}};
  std::vector<size_t> cuts;
  while (!todo.empty()) {
    const auto [a, b] = todo.back();
    todo.pop_back();
    size_t worst = a;
    double most = tol;
    for (size_t k = a + 1; k < b; ++k) {
      const double s = (pts[k].f - pts[a].f) / (pts[b].f - pts[a].f);
      const double d = std::fabs(z[a] + s * (z[b] - z[a]) - z[k]);
      if (d > most || std::isnan(d)) most = std::isnan(d) ? 1e300 : d, worst = k;
    }
    if (worst == a) continue;
    cuts.push_back(worst);
    todo.push_back({a, worst}), todo.push_back({worst, b});
  }
  std::sort(cuts.begin(), cuts.end());
  for (size_t k : cuts) out.push_back(pts[k].p);
}

void split_outline_edges(WorldMesh& m, const std::vector<P2>& pts) {
  if (pts.empty() || m.tri.empty()) return;
  std::vector<uint32_t> outline = outline_half_edges(m);
  for (const P2& p : pts) {
    size_t hit = 0, count = 0;
    for (size_t j = 0; j < outline.size(); ++j) {
      const uint32_t i = outline[j];
      const uint32_t a = m.tri[i], b = m.tri[i / 3 * 3 + (i % 3 + 1) % 3];
      if (seg_dist2(p, {m.x[a], m.y[a]}, {m.x[b], m.y[b]}) <= 1e-12) hit = j, ++count;
    }
    if (count != 1) continue;  // (at a vertex: on two outline edges)
    const uint32_t i = outline[hit];
    const size_t t0 = i / 3 * 3, k = i % 3;
    const uint32_t a = m.tri[t0 + k], b = m.tri[t0 + (k + 1) % 3], c = m.tri[t0 + (k + 2) % 3];
    // (From the end first in position order: the tile across, which has the edge the other way
    // round, interpolates the same bits.)
    uint32_t lo = a, hi = b;
    if (std::make_pair(m.x[hi], m.y[hi]) < std::make_pair(m.x[lo], m.y[lo])) std::swap(lo, hi);
    const double len = std::hypot(m.x[hi] - m.x[lo], m.y[hi] - m.y[lo]);
    const double f = std::hypot(p[0] - m.x[lo], p[1] - m.y[lo]) / len;
    if (!(f > 0 && f < 1)) continue;
    auto lerp = [&](double u, double v) { return u + f * (v - u); };
    const uint32_t q = m.add(p[0], p[1], lerp(m.z[lo], m.z[hi]), float(lerp(m.u[lo], m.u[hi])),
                             float(lerp(m.v[lo], m.v[hi])));
    m.tri[t0] = a, m.tri[t0 + 1] = q, m.tri[t0 + 2] = c;
    m.tri.insert(m.tri.end(), {q, b, c});
    // The triangle's half-edges moved: a -> q at t0 (the hit), q -> b at the new triangle's
    // first, and an outline edge among its other two (a corner triangle's) with them: c -> a to
    // t0 + 2, b -> c to the new triangle's second.
    const uint32_t bc = uint32_t(t0 + (k + 1) % 3), ca = uint32_t(t0 + (k + 2) % 3);
    const uint32_t added = uint32_t(m.tri.size() - 3);
    for (uint32_t& e : outline)
      if (e == ca && e != i)
        e = uint32_t(t0 + 2);
      else if (e == bc && e != i)
        e = added + 1;
    outline[hit] = uint32_t(t0);
    outline.push_back(added);
  }
}

}  // namespace r3dm::exec
