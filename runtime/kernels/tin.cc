#include "runtime/kernels/tin.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <queue>

namespace r3dm {

namespace {

struct Tri {
  std::array<int, 3> v;  // vertex ids, counter-clockwise
  std::array<int, 3> n;  // n[k]: triangle across edge (v[k], v[k+1]), -1 on the tile border
};

class Builder {
 public:
  Builder(const std::vector<float>& z, int n, double tol) : z_(z), n_(n), tol_(tol) {}

  GridTin run() {
    const int c0 = add_vertex(0, 0), c1 = add_vertex(n_, 0), c2 = add_vertex(n_, n_),
              c3 = add_vertex(0, n_);
    tris_.push_back({{c0, c1, c2}, {-1, -1, 1}});
    tris_.push_back({{c0, c2, c3}, {0, -1, -1}});
    stamp_.assign(2, 0);
    // Borders first, each in a canonical direction so that neighbours agree.
    border(0, 0, 1, 0);   // south, increasing i
    border(0, n_, 1, 0);  // north
    border(0, 0, 0, 1);   // west, increasing j
    border(n_, 0, 0, 1);  // east
    queue_ = {};
    for (int t = 0; t < int(tris_.size()); ++t) scan(t);
    while (!queue_.empty()) {
      Candidate c = queue_.top();
      queue_.pop();
      if (c.stamp != stamp_[c.tri]) continue;  // triangle changed since it was scanned
      insert(c.tri, c.i, c.j);
    }
    GridTin out;
    out.vi = vi_;
    out.vj = vj_;
    out.triangles.reserve(tris_.size() * 3);
    for (const Tri& t : tris_)
      for (int k = 0; k < 3; ++k) out.triangles.push_back(uint32_t(t.v[k]));
    return out;
  }

 private:
  struct Candidate {
    double err;
    int64_t sample;
    int tri, i, j;
    uint32_t stamp;
    bool operator<(const Candidate& o) const {
      return err != o.err ? err < o.err : sample > o.sample;  // larger error, then lower index
    }
  };

  double zat(int i, int j) const { return z_[size_t(j) * size_t(n_ + 1) + size_t(i)]; }
  int add_vertex(int i, int j) {
    vi_.push_back(i);
    vj_.push_back(j);
    return int(vi_.size()) - 1;
  }

  static int64_t orient(int64_t ax, int64_t ay, int64_t bx, int64_t by, int64_t cx, int64_t cy) {
    return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
  }
  int64_t orient_v(int a, int b, int64_t px, int64_t py) const {
    return orient(vi_[a], vj_[a], vi_[b], vj_[b], px, py);
  }
  // > 0 when d lies strictly inside the circumcircle of counter-clockwise (a, b, c).
  bool in_circle(int a, int b, int c, int d) const {
    const int64_t adx = vi_[a] - vi_[d], ady = vj_[a] - vj_[d];
    const int64_t bdx = vi_[b] - vi_[d], bdy = vj_[b] - vj_[d];
    const int64_t cdx = vi_[c] - vi_[d], cdy = vj_[c] - vj_[d];
    const int64_t ad = adx * adx + ady * ady, bd = bdx * bdx + bdy * bdy,
                  cd = cdx * cdx + cdy * cdy;
    const int64_t det =
        adx * (bdy * cd - bd * cdy) - ady * (bdx * cd - bd * cdx) + ad * (bdx * cdy - bdy * cdx);
    return det > 0;
  }

  // 1-D Douglas-Peucker along one border, then insertion of the kept samples.
  void border(int i0, int j0, int di, int dj) {
    std::vector<int> keep;
    dp(i0, j0, di, dj, 0, n_, keep);
    for (int s : keep) {
      const int i = i0 + di * s, j = j0 + dj * s;
      insert(locate_border(i, j), i, j);
    }
  }
  void dp(int i0, int j0, int di, int dj, int a, int b, std::vector<int>& keep) {
    if (b - a < 2) return;
    const double za = zat(i0 + di * a, j0 + dj * a), zb = zat(i0 + di * b, j0 + dj * b);
    double worst = -1;
    int at = -1;
    for (int s = a + 1; s < b; ++s) {
      const double t = double(s - a) / double(b - a);
      const double e = std::fabs(zat(i0 + di * s, j0 + dj * s) - (za + t * (zb - za)));
      if (e > worst) worst = e, at = s;
    }
    if (worst <= tol_) return;
    dp(i0, j0, di, dj, a, at, keep);
    keep.push_back(at);
    dp(i0, j0, di, dj, at, b, keep);
  }
  int locate_border(int i, int j) const {
    for (int t = 0; t < int(tris_.size()); ++t)
      for (int k = 0; k < 3; ++k)
        if (tris_[t].n[k] < 0 && orient_v(tris_[t].v[k], tris_[t].v[(k + 1) % 3], i, j) == 0 &&
            on_segment(tris_[t].v[k], tris_[t].v[(k + 1) % 3], i, j))
          return t;
    return -1;  // unreachable: every border sample lies on a border edge
  }
  bool on_segment(int a, int b, int i, int j) const {
    return std::min(vi_[a], vi_[b]) <= i && i <= std::max(vi_[a], vi_[b]) &&
           std::min(vj_[a], vj_[b]) <= j && j <= std::max(vj_[a], vj_[b]);
  }

  void touch(int t) {
    if (t >= int(stamp_.size())) stamp_.resize(size_t(t) + 1, 0);
    ++stamp_[t];
    dirty_.push_back(t);
  }
  int new_tri(const Tri& t) {
    tris_.push_back(t);
    const int id = int(tris_.size()) - 1;
    touch(id);
    return id;
  }
  void relink(int t, int from, int to) {
    if (t < 0) return;
    for (int& x : tris_[t].n)
      if (x == from) x = to;
  }

  // Inserts grid sample (i, j), which lies inside or on an edge of triangle t.
  void insert(int t, int i, int j) {
    const int p = add_vertex(i, j);
    int edge = -1;
    for (int k = 0; k < 3; ++k)
      if (orient_v(tris_[t].v[k], tris_[t].v[(k + 1) % 3], i, j) == 0) edge = k;
    std::vector<std::pair<int, int>> todo;
    const Tri T = tris_[t];
    if (edge < 0) {
      const int a = T.v[0], b = T.v[1], c = T.v[2];
      const int t1 = int(tris_.size()), t2 = t1 + 1;
      tris_[t] = {{a, b, p}, {T.n[0], t1, t2}};
      touch(t);
      new_tri({{b, c, p}, {T.n[1], t2, t}});
      new_tri({{c, a, p}, {T.n[2], t, t1}});
      relink(T.n[1], t, t1);
      relink(T.n[2], t, t2);
      todo = {{t, 0}, {t1, 0}, {t2, 0}};
    } else {
      const int a = T.v[edge], b = T.v[(edge + 1) % 3], c = T.v[(edge + 2) % 3];
      const int ta = T.n[(edge + 2) % 3], tb = T.n[(edge + 1) % 3], u = T.n[edge];
      if (u < 0) {
        const int t1 = int(tris_.size());
        tris_[t] = {{a, p, c}, {-1, t1, ta}};
        touch(t);
        new_tri({{p, b, c}, {-1, tb, t}});
        relink(tb, t, t1);
        todo = {{t, 2}, {t1, 1}};
      } else {
        const Tri U = tris_[u];
        int m = 0;
        while (!(U.v[m] == b && U.v[(m + 1) % 3] == a)) ++m;
        const int d = U.v[(m + 2) % 3], ua = U.n[(m + 1) % 3], ub = U.n[(m + 2) % 3];
        const int t1 = int(tris_.size()), u1 = t1 + 1;
        tris_[t] = {{a, p, c}, {u1, t1, ta}};
        touch(t);
        new_tri({{p, b, c}, {u, tb, t}});
        tris_[u] = {{b, p, d}, {t1, u1, ub}};
        touch(u);
        new_tri({{p, a, d}, {t, ua, u}});
        relink(tb, t, t1);
        relink(ua, u, u1);
        todo = {{t, 2}, {t1, 1}, {u, 2}, {u1, 1}};
      }
    }
    while (!todo.empty()) {
      auto [x, k] = todo.back();
      todo.pop_back();
      legalize(x, k, todo);
    }
    std::vector<int> dirty;
    dirty.swap(dirty_);
    std::sort(dirty.begin(), dirty.end());
    dirty.erase(std::unique(dirty.begin(), dirty.end()), dirty.end());
    for (int d : dirty) scan(d);
  }

  // Restores the Delaunay property across edge k of t (the edge opposite the new vertex).
  void legalize(int t, int k, std::vector<std::pair<int, int>>& todo) {
    const int u = tris_[t].n[k];
    if (u < 0) return;
    const Tri T = tris_[t], U = tris_[u];
    const int a = T.v[k], b = T.v[(k + 1) % 3], c = T.v[(k + 2) % 3];
    int m = 0;
    while (!(U.v[m] == b && U.v[(m + 1) % 3] == a)) ++m;
    const int d = U.v[(m + 2) % 3];
    if (!in_circle(a, b, c, d)) return;
    const int ta = T.n[(k + 2) % 3], tb = T.n[(k + 1) % 3];
    const int ua = U.n[(m + 1) % 3], ub = U.n[(m + 2) % 3];
    tris_[t] = {{c, a, d}, {ta, ua, u}};
    tris_[u] = {{d, b, c}, {ub, tb, t}};
    relink(ua, u, t);
    relink(tb, t, u);
    touch(t);
    touch(u);
    todo.push_back({t, 1});
    todo.push_back({u, 0});
  }

  // Finds the interior sample of triangle t farthest from its plane; queues it if too far.
  void scan(int t) {
    const Tri& T = tris_[t];
    const int a = T.v[0], b = T.v[1], c = T.v[2];
    const int imin = std::max(1, std::min({vi_[a], vi_[b], vi_[c]}));
    const int imax = std::min(n_ - 1, std::max({vi_[a], vi_[b], vi_[c]}));
    const int jmin = std::max(1, std::min({vj_[a], vj_[b], vj_[c]}));
    const int jmax = std::min(n_ - 1, std::max({vj_[a], vj_[b], vj_[c]}));
    const double area = double(orient_v(a, b, vi_[c], vj_[c]));
    if (area <= 0) return;
    const double za = zat(vi_[a], vj_[a]), zb = zat(vi_[b], vj_[b]), zc = zat(vi_[c], vj_[c]);
    double worst = tol_;
    int wi = -1, wj = -1;
    for (int j = jmin; j <= jmax; ++j) {
      for (int i = imin; i <= imax; ++i) {
        const int64_t w0 = orient_v(b, c, i, j), w1 = orient_v(c, a, i, j),
                      w2 = orient_v(a, b, i, j);
        if (w0 < 0 || w1 < 0 || w2 < 0) continue;
        const double zi = (double(w0) * za + double(w1) * zb + double(w2) * zc) / area;
        const double e = std::fabs(zat(i, j) - zi);
        if (e > worst) worst = e, wi = i, wj = j;
      }
    }
    if (wi >= 0) queue_.push({worst, int64_t(wj) * (n_ + 1) + wi, t, wi, wj, stamp_[t]});
  }

  const std::vector<float>& z_;
  const int n_;
  const double tol_;
  std::vector<int32_t> vi_, vj_;
  std::vector<Tri> tris_;
  std::vector<uint32_t> stamp_;
  std::vector<int> dirty_;
  std::priority_queue<Candidate> queue_;
};

}  // namespace

GridTin build_grid_tin(const std::vector<float>& z, int n, double tolerance) {
  return Builder(z, n, tolerance).run();
}

}  // namespace r3dm
