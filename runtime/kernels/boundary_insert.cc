#include "runtime/kernels/boundary_insert.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace r3dm {

uint32_t WorldMesh::add(double px, double py, double pz, float pu, float pv) {
  x.push_back(px), y.push_back(py), z.push_back(pz), u.push_back(pu), v.push_back(pv);
  return uint32_t(x.size() - 1);
}

namespace {

using P2 = std::array<double, 2>;

double orient(double ax, double ay, double bx, double by, double cx, double cy) {
  return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
}

bool lex_less(const WorldMesh& m, uint32_t a, uint32_t b) {
  return m.x[a] != m.x[b] ? m.x[a] < m.x[b] : m.y[a] < m.y[b];
}

// New vertex on edge (a, b) at parameter t from the canonical endpoint.
uint32_t split_point(WorldMesh& m, uint32_t a, uint32_t b, double t) {
  auto lerp = [t](double p, double q) { return p + t * (q - p); };
  auto lerpf = [t](float p, float q) { return float(double(p) + t * (double(q) - double(p))); };
  return m.add(lerp(m.x[a], m.x[b]), lerp(m.y[a], m.y[b]), lerp(m.z[a], m.z[b]),
               lerpf(m.u[a], m.u[b]), lerpf(m.v[a], m.v[b]));
}

// Parameter along canonical edge (a, b) where the canonical segment crosses it, if properly.
bool crossing(const WorldMesh& m, uint32_t a, uint32_t b, const P2& p, const P2& q, double& t) {
  if (lex_less(m, b, a)) std::swap(a, b);
  const double d1 = orient(p[0], p[1], q[0], q[1], m.x[a], m.y[a]);
  const double d2 = orient(p[0], p[1], q[0], q[1], m.x[b], m.y[b]);
  const double d3 = orient(m.x[a], m.y[a], m.x[b], m.y[b], p[0], p[1]);
  const double d4 = orient(m.x[a], m.y[a], m.x[b], m.y[b], q[0], q[1]);
  if (!(((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))))
    return false;
  t = d1 / (d1 - d2);
  return t > 0 && t < 1;
}

uint64_t edge_key(uint32_t a, uint32_t b) {
  return a < b ? (uint64_t(a) << 32 | b) : (uint64_t(b) << 32 | a);
}

// Inserts a point: splits the triangle containing it (or the edges it lies on).
void insert_point(WorldMesh& m, const P2& p) {
  const size_t nt = m.tri.size() / 3;
  for (size_t t = 0; t < nt; ++t) {
    const uint32_t a = m.tri[3 * t], b = m.tri[3 * t + 1], c = m.tri[3 * t + 2];
    const double w0 = orient(m.x[b], m.y[b], m.x[c], m.y[c], p[0], p[1]);
    const double w1 = orient(m.x[c], m.y[c], m.x[a], m.y[a], p[0], p[1]);
    const double w2 = orient(m.x[a], m.y[a], m.x[b], m.y[b], p[0], p[1]);
    if (w0 < 0 || w1 < 0 || w2 < 0) continue;
    if ((w0 == 0) + (w1 == 0) + (w2 == 0) >= 2) return;  // an existing vertex
    if (w0 > 0 && w1 > 0 && w2 > 0) {
      const double s = w0 + w1 + w2;
      const double l0 = w0 / s, l1 = w1 / s, l2 = 1 - l0 - l1;
      const uint32_t n = m.add(p[0], p[1], l0 * m.z[a] + l1 * m.z[b] + l2 * m.z[c],
                               float(l0 * m.u[a] + l1 * m.u[b] + l2 * m.u[c]),
                               float(l0 * m.v[a] + l1 * m.v[b] + l2 * m.v[c]));
      m.tri[3 * t + 2] = n;
      m.tri.insert(m.tri.end(), {b, c, n, c, a, n});
      return;
    }
    // On an edge: split it, and the triangle on its other side, at one shared vertex.
    const int k = w0 == 0 ? 1 : w1 == 0 ? 2 : 0;  // the edge (v[k], v[k+1]) holds p
    uint32_t ea = m.tri[3 * t + size_t(k)], eb = m.tri[3 * t + size_t((k + 1) % 3)];
    if (lex_less(m, eb, ea)) std::swap(ea, eb);
    const double len = std::hypot(m.x[eb] - m.x[ea], m.y[eb] - m.y[ea]);
    const double tt = len > 0 ? std::hypot(p[0] - m.x[ea], p[1] - m.y[ea]) / len : 0.0;
    const uint32_t n = split_point(m, ea, eb, tt);
    m.x[n] = p[0], m.y[n] = p[1];  // exactly the requested point
    std::vector<uint32_t> out;
    for (size_t u = 0; u < m.tri.size() / 3; ++u) {
      const uint32_t v[3] = {m.tri[3 * u], m.tri[3 * u + 1], m.tri[3 * u + 2]};
      int e = -1;
      for (int j = 0; j < 3; ++j)
        if ((v[j] == ea && v[(j + 1) % 3] == eb) || (v[j] == eb && v[(j + 1) % 3] == ea)) e = j;
      if (e < 0) {
        out.insert(out.end(), v, v + 3);
        continue;
      }
      const uint32_t p0 = v[e], p1 = v[(e + 1) % 3], p2 = v[(e + 2) % 3];
      out.insert(out.end(), {p0, n, p2, n, p1, p2});
    }
    m.tri.swap(out);
    return;
  }
}

}  // namespace

void insert_segment(WorldMesh& m, P2 p, P2 q) {
  if (q < p) std::swap(p, q);  // canonical segment order
  insert_point(m, p);
  insert_point(m, q);
  // Every edge crossed properly gets one vertex, shared by the triangles on both sides. A
  // triangle whose box misses the segment's has no such edge: the test is skipped (a coarse tile
  // under hundreds of edits takes thousands of segments, each scanning every triangle).
  const double sx0 = std::min(p[0], q[0]), sx1 = std::max(p[0], q[0]);
  const double sy0 = std::min(p[1], q[1]), sy1 = std::max(p[1], q[1]);
  std::map<uint64_t, uint32_t> split;
  const size_t nt = m.tri.size() / 3;
  std::vector<char> near(nt, 0);  // the triangle's box meets the segment's
  for (size_t t = 0; t < nt; ++t) {
    const uint32_t a0 = m.tri[3 * t], b0 = m.tri[3 * t + 1], c0 = m.tri[3 * t + 2];
    if (std::max({m.x[a0], m.x[b0], m.x[c0]}) < sx0 ||
        std::min({m.x[a0], m.x[b0], m.x[c0]}) > sx1 ||
        std::max({m.y[a0], m.y[b0], m.y[c0]}) < sy0 || std::min({m.y[a0], m.y[b0], m.y[c0]}) > sy1)
      continue;
    near[t] = 1;
    for (int k = 0; k < 3; ++k) {
      uint32_t a = m.tri[3 * t + size_t(k)], b = m.tri[3 * t + size_t((k + 1) % 3)];
      const uint64_t key = edge_key(a, b);
      if (split.count(key)) continue;
      double tt;
      if (!crossing(m, a, b, p, q, tt)) continue;
      if (lex_less(m, b, a)) std::swap(a, b);
      split[key] = split_point(m, a, b, tt);
    }
  }
  if (split.empty()) return;
  std::vector<uint32_t> out;
  out.reserve(m.tri.size() + 6 * split.size());
  for (size_t t = 0; t < nt; ++t) {
    const uint32_t v[3] = {m.tri[3 * t], m.tri[3 * t + 1], m.tri[3 * t + 2]};
    if (!near[t]) {
      out.insert(out.end(), v, v + 3);
      continue;
    }
    int64_t s[3];
    int count = 0;
    for (int k = 0; k < 3; ++k) {
      auto it = split.find(edge_key(v[k], v[(k + 1) % 3]));
      s[k] = it == split.end() ? -1 : int64_t(it->second);
      count += s[k] >= 0;
    }
    if (count == 0) {
      out.insert(out.end(), v, v + 3);
    } else if (count == 1) {
      const int k = s[0] >= 0 ? 0 : s[1] >= 0 ? 1 : 2;
      const uint32_t a = v[k], b = v[(k + 1) % 3], c = v[(k + 2) % 3], n = uint32_t(s[k]);
      out.insert(out.end(), {a, n, c, n, b, c});
    } else if (count == 2) {
      // The unsplit edge is (v[k], v[k+1]) ... rotate so the split edges are k+1 and k+2.
      const int k = s[0] < 0 ? 0 : s[1] < 0 ? 1 : 2;
      const uint32_t a = v[k], b = v[(k + 1) % 3], c = v[(k + 2) % 3];
      const uint32_t nbc = uint32_t(s[(k + 1) % 3]), nca = uint32_t(s[(k + 2) % 3]);
      // Triangle (nbc, c, nca) on one side; quad (a, b, nbc, nca) split along its shorter diagonal.
      out.insert(out.end(), {nbc, c, nca});
      const double d1 = std::hypot(m.x[a] - m.x[nbc], m.y[a] - m.y[nbc]),
                   d2 = std::hypot(m.x[b] - m.x[nca], m.y[b] - m.y[nca]);
      if (d1 <= d2)
        out.insert(out.end(), {a, b, nbc, a, nbc, nca});
      else
        out.insert(out.end(), {a, b, nca, b, nbc, nca});
    } else {
      out.insert(out.end(), v, v + 3);  // three crossings by one line: impossible; keep
    }
  }
  m.tri.swap(out);
}

std::vector<std::array<P2, 2>> boundary_segments(const std::vector<std::vector<P2>>& rings,
                                                 double blend, double arc_step) {
  std::vector<std::array<P2, 2>> segs;
  for (const auto& r : rings) {
    const size_t n = r.size();
    for (size_t i = 0; i < n; ++i) segs.push_back({r[i], r[(i + 1) % n]});
    if (blend <= 0) continue;
    // Outward normal of edge a->b is its right side for counter-clockwise outer rings and
    // clockwise holes alike (the region is on the left of both).
    auto normal = [](const P2& a, const P2& b) {
      const double dx = b[0] - a[0], dy = b[1] - a[1], l = std::hypot(dx, dy);
      return P2{dy / l, -dx / l};
    };
    for (size_t i = 0; i < n; ++i) {
      const P2& a = r[i];
      const P2& b = r[(i + 1) % n];
      const P2& c = r[(i + 2) % n];
      const P2 n1 = normal(a, b), n2 = normal(b, c);
      segs.push_back({P2{a[0] + blend * n1[0], a[1] + blend * n1[1]},
                      P2{b[0] + blend * n1[0], b[1] + blend * n1[1]}});
      const double turn = (b[0] - a[0]) * (c[1] - b[1]) - (b[1] - a[1]) * (c[0] - b[0]);
      if (turn <= 0) continue;  // concave corner: the parallel edges overlap inside the band
      double a1 = std::atan2(n1[1], n1[0]), a2 = std::atan2(n2[1], n2[0]);
      while (a2 < a1) a2 += 2 * M_PI;  // at a convex (left) turn the normal turns left too
      const int steps = std::max(1, int(std::ceil((a2 - a1) / arc_step)));
      P2 prev{b[0] + blend * n1[0], b[1] + blend * n1[1]};
      for (int s = 1; s <= steps; ++s) {
        const double ang = a1 + (a2 - a1) * s / steps;
        const P2 cur{b[0] + blend * std::cos(ang), b[1] + blend * std::sin(ang)};
        segs.push_back({prev, cur});
        prev = cur;
      }
    }
  }
  return segs;
}

}  // namespace r3dm
