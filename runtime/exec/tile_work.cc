#include "runtime/exec/tile_work.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <osg/Geode>
#include <osg/Geometry>

#include "runtime/kernels/covered_clip.h"
#include "runtime/kernels/flat_merge.h"
#include "runtime/kernels/point_insert.h"

namespace r3dm::exec {

std::vector<std::array<int64_t, 9>> triangle_set(const WorldMesh& m,
                                                 const std::array<double, 3>& origin) {
  std::vector<std::array<int64_t, 9>> out;
  auto q = [](double v) { return int64_t(std::llround(v * 1e4)); };
  for (size_t t = 0; t + 2 < m.tri.size(); t += 3) {
    std::array<std::array<int64_t, 3>, 3> c;
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = m.tri[t + size_t(k)];
      c[size_t(k)] = {q(m.x[v] - origin[0]), q(m.y[v] - origin[1]), q(m.z[v] - origin[2])};
    }
    const size_t s = size_t(std::min_element(c.begin(), c.end()) - c.begin());
    std::array<int64_t, 9> r;
    for (size_t k = 0; k < 3; ++k)
      for (size_t d = 0; d < 3; ++d) r[3 * k + d] = c[(s + k) % 3][d];
    out.push_back(r);
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::array<int64_t, 3>> border_set(const WorldMesh& m,
                                               const std::array<double, 4>& sq) {
  std::vector<std::array<int64_t, 3>> out;
  const double eps = 1e-6 * (sq[2] - sq[0]);
  for (size_t v = 0; v < m.size(); ++v)
    if (std::fabs(m.x[v] - sq[0]) < eps || std::fabs(m.x[v] - sq[2]) < eps ||
        std::fabs(m.y[v] - sq[1]) < eps || std::fabs(m.y[v] - sq[3]) < eps)
      out.push_back(
          {std::llround(m.x[v] * 1e4), std::llround(m.y[v] * 1e4), std::llround(m.z[v] * 1e3)});
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

void insert_edit_boundaries(TileWork& w, const std::vector<const Segments*>& boundaries,
                            const std::array<double, 4>& tile_box) {
  // A segment within the snap distance of the border counts in both neighbours (the kernel
  // snaps its ends there), so the margin is wider than the snap distance.
  const double m = 2 * kBoundarySnap;
  std::vector<Segment2> segs;
  for (const Segments* b : boundaries)
    for (const auto& s : *b) {
      const double x0 = std::min(s[0][0], s[1][0]), x1 = std::max(s[0][0], s[1][0]);
      const double y0 = std::min(s[0][1], s[1][1]), y1 = std::max(s[0][1], s[1][1]);
      if (x1 < tile_box[0] - m || x0 > tile_box[2] + m || y1 < tile_box[1] - m ||
          y0 > tile_box[3] + m)
        continue;
      segs.push_back(s);
    }
  w.boundary_failures += insert_boundaries(w.mesh, segs).walk_failures;
}

void insert_ahead(TileWork& w, const std::vector<const Segments*>& boundaries,
                  const std::array<double, 4>& tile_box, const std::vector<const HeightOp*>& ops) {
  // (Only what a later flatten leaves visible: clip_covered.)
  const std::vector<Segments> visible = clip_covered(boundaries, ops);
  std::vector<const Segments*> in;
  for (const Segments& s : visible) in.push_back(&s);
  insert_edit_boundaries(w, in, tile_box);
  w.inserted = boundaries;
}

TileWork load_work(const TileMesh& m) {
  TileWork w;
  w.original = m;
  for (size_t v = 0; v < m.vertex_count(); ++v)
    w.mesh.add(m.anchor[0] + double(m.xyz[3 * v]), m.anchor[1] + double(m.xyz[3 * v + 1]),
               m.anchor[2] + double(m.xyz[3 * v + 2]), m.uv.empty() ? 0.f : m.uv[2 * v],
               m.uv.empty() ? 0.f : m.uv[2 * v + 1]);
  w.mesh.tri = m.indices;
  return w;
}

void insert_level_points(TileWork& w, const std::vector<std::array<double, 2>>& points,
                         const std::array<double, 4>& tile_box, double max_dz) {
  insert_points(w.mesh, points, tile_box, border_band(tile_box), max_dz);
}

namespace {

// Each vertex's index in the file (kept ones, in order); `count` gets how many there are.
std::vector<uint32_t> file_index(const TileWork& w, uint32_t& count) {
  std::vector<uint32_t> index(w.mesh.size());
  count = 0;
  for (size_t i = 0; i < w.mesh.size(); ++i)
    if (w.kept(i)) index[i] = count++;
  return index;
}

}  // namespace

WorldMesh live_mesh(const TileWork& w) {
  WorldMesh out;
  uint32_t count = 0;
  const std::vector<uint32_t> index = file_index(w, count);
  for (size_t i = 0; i < w.mesh.size(); ++i)
    if (w.kept(i)) out.add(w.mesh.x[i], w.mesh.y[i], w.mesh.z[i], w.mesh.u[i], w.mesh.v[i]);
  out.tri.reserve(w.mesh.tri.size());
  for (uint32_t i : w.mesh.tri) out.tri.push_back(index[i]);
  return out;
}

void thin_flat(TileWork& w, const std::array<double, 4>& tile_box, double budget,
               bool exact_insides) {
  if (w.replaced) return;
  constexpr double kExact = 1e-6;
  const double lossy = std::max(budget, kExact);
  std::vector<double> tol(w.mesh.size(), kExact);
  for (size_t v = 0; v < w.mesh.size(); ++v) {
    const uint8_t t = w.touch_at(v);
    if (v < w.original.vertex_count() && w.z_as_read(v))
      tol[v] = 0;
    else if (t == 1 || (t == 2 && !exact_insides))
      tol[v] = lossy;
  }
  // A triangle from a footprint's edge (inside) to ground no edit moved lies in the blend band or
  // the wall between them: the band's budget, though its corners on the two edges stay exact.
  std::vector<double> tri_tol(w.mesh.tri.size() / 3, 0.0);
  for (size_t t = 0; t < tri_tol.size(); ++t) {
    bool inside = false, ground = false;
    for (size_t k = 0; k < 3; ++k) {
      const uint8_t touch = w.touch_at(w.mesh.tri[3 * t + k]);
      inside = inside || touch == 2, ground = ground || touch == 0;
    }
    if (inside && ground) tri_tol[t] = lossy;
  }
  // No new triangle thinner than float storage can hold at this tile's size (about 6e-8 of the
  // coordinates' magnitude, local to the anchor), or than the boundary snap.
  const double side = std::max(tile_box[2] - tile_box[0], tile_box[3] - tile_box[1]);
  thin_within(w.mesh, tol, w.removed, 1e-5, std::max(kBoundarySnap, 1e-6 * side), &tri_tol);
}

void store(TileWork& w, osg::MatrixTransform& t) {
  const TileMesh& o = w.original;
  osg::Geometry* g = nullptr;
  osg::Geode* geode = t.getChild(0)->asGeode();
  for (unsigned i = 0; i < geode->getNumDrawables() && !g; ++i)
    if (geode->getDrawable(i)->getName() == kTerrainGeometryName)
      g = geode->getDrawable(i)->asGeometry();
  if (!g) g = geode->getDrawable(0)->asGeometry();
  const size_t n = w.mesh.size(), n0 = w.replaced ? 0 : o.vertex_count();
  uint32_t kept = 0;
  const std::vector<uint32_t> index = file_index(w, kept);
  auto* v = new osg::Vec3Array(kept);
  auto* uv = new osg::Vec2Array(kept);
  for (size_t i = 0; i < n; ++i) {
    if (!w.kept(i)) continue;
    osg::Vec3& p = (*v)[index[i]];
    if (i < n0) {
      const float z = float(w.mesh.z[i] - o.anchor[2]);
      p.set(o.xyz[3 * i], o.xyz[3 * i + 1], w.z_as_read(i) ? o.xyz[3 * i + 2] : z);
      if (p.z() != o.xyz[3 * i + 2]) ++w.moved;
    } else {
      p.set(float(w.mesh.x[i] - o.anchor[0]), float(w.mesh.y[i] - o.anchor[1]),
            float(w.mesh.z[i] - o.anchor[2]));
    }
    (*uv)[index[i]].set(w.mesh.u[i], w.mesh.v[i]);
  }
  g->setVertexArray(v);
  if (!o.uv.empty()) g->setTexCoordArray(0, uv, osg::Array::BIND_PER_VERTEX);
  g->removePrimitiveSet(0, g->getNumPrimitiveSets());
  auto* de = new osg::DrawElementsUInt(GL_TRIANGLES);
  de->reserve(w.mesh.tri.size());
  for (uint32_t i : w.mesh.tri) de->push_back(index[i]);
  g->addPrimitiveSet(de);
  g->dirtyBound();
  w.added_triangles = w.mesh.tri.size() / 3 > o.indices.size() / 3
                          ? w.mesh.tri.size() / 3 - o.indices.size() / 3
                          : 0;
}

Status check_anchor(const TileGrid& g, const TileKey& k, const std::array<double, 3>& t,
                    const std::string& where) {
  const double x = g.center_x(k), y = g.center_y(k);
  if (std::isfinite(t[0]) && std::isfinite(t[1]) && std::isfinite(t[2]) &&
      std::fabs(t[0] - x) <= 1e-3 && std::fabs(t[1] - y) <= 1e-3 && std::fabs(t[2]) <= 1e-3)
    return {};
  char b[256];
  std::snprintf(
      b, sizeof b,
      ": %s is at (%.3f, %.3f, %.3f), not at its anchor (%.3f, %.3f, 0): the file is corrupt",
      k.name().c_str(), t[0], t[1], t[2], x, y);
  return Status::input_error(where + b);
}

bool unchanged(const TileWork& w) {
  if (w.replaced) return false;
  const size_t n0 = w.original.vertex_count();
  for (size_t v = 0; v < w.mesh.size(); ++v)
    if (v < n0 ? !w.kept(v) || !w.z_as_read(v) : w.kept(v)) return false;
  if (w.mesh.tri == w.original.indices) return true;
  // The same triangles in another order (an edit that changed nothing, whose boundary went in
  // and was thinned out again): the tile is as it was, and keeps its bytes.
  auto canonical = [](const std::vector<uint32_t>& t) {
    std::vector<std::array<uint32_t, 3>> out;
    for (size_t i = 0; i + 2 < t.size(); i += 3) {
      std::array<uint32_t, 3> a{t[i], t[i + 1], t[i + 2]};
      std::rotate(a.begin(), std::min_element(a.begin(), a.end()), a.end());
      out.push_back(a);
    }
    std::sort(out.begin(), out.end());
    return out;
  };
  return w.mesh.tri.size() == w.original.indices.size() &&
         canonical(w.mesh.tri) == canonical(w.original.indices);
}

}  // namespace r3dm::exec
