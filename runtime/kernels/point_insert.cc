#include "runtime/kernels/point_insert.h"

#include <algorithm>
#include <cmath>

#include "runtime/bounds.h"
#include "runtime/kernels/boundary_pass.h"
#include "runtime/kernels/tri_mesh.h"

namespace r3dm {
namespace {

using P = std::array<double, 2>;

// Marks the vertices Douglas-Peucker keeps between ring[i] and ring[j] (indices modulo n), with
// an explicit stack: a ring of many kept vertices must not exhaust the call stack.
void keep_between(const std::vector<P>& r, size_t i0, size_t j0, double tol,
                  std::vector<uint8_t>& keep) {
  const size_t n = r.size();
  std::vector<std::pair<size_t, size_t>> todo{{i0, j0}};
  while (!todo.empty()) {
    const auto [i, j] = todo.back();
    todo.pop_back();
    size_t best = 0;
    double far = tol * tol;  // squared distances
    for (size_t k = (i + 1) % n; k != j; k = (k + 1) % n) {
      const double d = seg_dist2(r[k], r[i], r[j]);
      if (d > far) far = d, best = k;
    }
    if (!(far > tol * tol)) continue;
    keep[best] = 1;
    todo.push_back({i, best});
    todo.push_back({best, j});
  }
}

}  // namespace

std::vector<P> simplify_ring(const std::vector<P>& ring, double tol, double min_extent) {
  std::vector<P> r = ring;
  if (r.size() > 1 && r.front() == r.back()) r.pop_back();
  if (r.size() < 3) return {};
  Bounds2 box;
  box.add_all(r);
  if (box.max[0] - box.min[0] < min_extent && box.max[1] - box.min[1] < min_extent) return {};
  // Anchors: the lexicographically first vertex (a corner of the ring's hull) and the vertex
  // farthest from it, found in O(n); the first is dropped again below when the tolerance allows.
  size_t a = 0, b = 0;
  for (size_t i = 1; i < r.size(); ++i)
    if (r[i] < r[a]) a = i;
  double far = 0;
  for (size_t i = 0; i < r.size(); ++i)
    if (double d = std::hypot(r[i][0] - r[a][0], r[i][1] - r[a][1]); d > far) far = d, b = i;
  if (a == b) return {};
  std::vector<uint8_t> keep(r.size(), 0);
  keep[a] = keep[b] = 1;
  keep_between(r, a, b, tol, keep);
  keep_between(r, b, a, tol, keep);
  std::vector<P> out;
  size_t at_a = 0;
  for (size_t i = 0; i < r.size(); ++i)
    if (keep[i]) {
      if (i == a) at_a = out.size();
      out.push_back(r[i]);
    }
  const size_t k = out.size();
  if (k > 3 && seg_dist2(out[at_a], out[(at_a + k - 1) % k], out[(at_a + 1) % k]) <= tol * tol)
    out.erase(out.begin() + long(at_a));
  return out;
}

LevelOutline level_outline(const std::vector<std::vector<P>>& rings, double spacing) {
  LevelOutline o;
  for (const auto& ring : rings) {
    const std::vector<P> r = simplify_ring(ring, 0.5 * spacing, spacing);
    for (size_t i = 0; i < r.size(); ++i) {
      o.corners.push_back(r[i]);
      o.edges.push_back({r[i], r[(i + 1) % r.size()]});
    }
  }
  return o;
}

size_t insert_points(WorldMesh& m, const std::vector<P>& points, const std::array<double, 4>& sq,
                     double band, double max_dz) {
  if (m.tri.empty()) return 0;
  const size_t before = m.size();
  TriMesh t(m);
  for (const P& p : points) {
    if (!clear_of_border(p, sq, band)) continue;
    const TriMesh::Location at = t.locate(p, kBoundarySnap);
    if (at.tri < 0 || at.vertex >= 0) continue;
    if (at.edge < 0) {
      t.legalize(t.split_triangle(at.tri, p), max_dz);
      continue;
    }
    if (t.tri(at.tri).n[size_t(at.edge)] < 0) continue;  // on the mesh's outline: never split
    const double s = t.edge_param(at.tri, at.edge, p);
    if (s > 0 && s < 1) t.legalize(t.split_edge(at.tri, at.edge, s), max_dz);
  }
  t.finish();
  return m.size() - before;
}

}  // namespace r3dm
