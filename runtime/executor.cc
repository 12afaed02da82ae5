#include "runtime/executor.h"

#include <osg/Geode>
#include <osg/Geometry>
#include <osg/PagedLOD>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <set>
#include <thread>

#include "runtime/fsutil.h"
#include "runtime/lock_file.h"
#include "runtime/output_dir.h"
#include "runtime/safe_write.h"
#include "runtime/source_tree.h"
#include "runtime/json.h"
#include "runtime/kernels/boundary_insert.h"
#include "runtime/kernels/height_ops.h"
#include "runtime/kernels/propagate.h"
#include "runtime/model_io.h"
#include "runtime/model_pieces.h"
#include "runtime/sha256.h"
#include "runtime/texture_atlas.h"
#include "runtime/tile_io.h"
#include "runtime/version.h"

namespace r3dm {

namespace fs = std::filesystem;

namespace {

HeightOp make_op(const PlanEdit& e) {
  HeightOp op;
  op.kind = e.kind == "offset" ? HeightOp::Kind::kOffset : HeightOp::Kind::kFlatten;
  for (const PlanPolygon& p : e.polygons) {
    op.outers.push_back(p.outer);
    op.holes.push_back(p.holes);
  }
  op.blend = e.blend;
  op.a = e.plane_a, op.b = e.plane_b, op.c = e.plane_c;
  op.dz = e.dz;
  op.mode = e.mode == "cut" ? HeightOp::Mode::kCut : e.mode == "fill" ? HeightOp::Mode::kFill : HeightOp::Mode::kBoth;
  return op;
}

std::vector<std::vector<std::array<double, 2>>> rings_of(const PlanEdit& e) {
  std::vector<std::vector<std::array<double, 2>>> r;
  for (const PlanPolygon& p : e.polygons) {
    r.push_back(p.outer);
    for (const auto& h : p.holes) r.push_back(h);
  }
  return r;
}

// A tile's terrain, in world coordinates, with what is needed to write it back.
struct TileWork {
  TileMesh original;        // as read
  WorldMesh mesh;           // being edited
  size_t moved = 0;         // original vertices whose z changed
  size_t added_triangles = 0;
  bool replaced = false;    // a patch replaced the whole mesh
};

// The triangles of a mesh as position triplets rounded to 0.1 mm, each rotated to start at its
// smallest corner, sorted: equal when two meshes describe the same surface whatever the vertex
// order or duplication a modelling tool's round trip introduced.
std::vector<std::array<int64_t, 9>> triangle_set(const WorldMesh& m, const std::array<double, 3>& origin) {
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

// Vertices on the tile square's border, rounded to 0.1 mm: what neighbours must agree on.
std::vector<std::array<int64_t, 3>> border_set(const WorldMesh& m, const std::array<double, 4>& sq) {
  std::vector<std::array<int64_t, 3>> out;
  const double eps = 1e-6 * (sq[2] - sq[0]);
  for (size_t v = 0; v < m.size(); ++v)
    if (std::fabs(m.x[v] - sq[0]) < eps || std::fabs(m.x[v] - sq[2]) < eps || std::fabs(m.y[v] - sq[1]) < eps || std::fabs(m.y[v] - sq[3]) < eps)
      out.push_back({std::llround(m.x[v] * 1e4), std::llround(m.y[v] * 1e4), std::llround(m.z[v] * 1e3)});
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

TileWork load_work(const TileMesh& m) {
  TileWork w;
  w.original = m;
  for (size_t v = 0; v < m.vertex_count(); ++v)
    w.mesh.add(m.anchor[0] + double(m.xyz[3 * v]), m.anchor[1] + double(m.xyz[3 * v + 1]), m.anchor[2] + double(m.xyz[3 * v + 2]),
               m.uv.empty() ? 0.f : m.uv[2 * v], m.uv.empty() ? 0.f : m.uv[2 * v + 1]);
  w.mesh.tri = m.indices;
  return w;
}

using Segments = std::vector<std::array<std::array<double, 2>, 2>>;

// Splits along the edit's boundary segments where they cross the tile, then applies `z_of` to
// every vertex the edit may touch.
template <class ZFn>
void edit_tile(TileWork& w, const Segments& segments, const HeightOp& op, const std::array<double, 4>& tile_box, ZFn z_of) {
  for (const auto& s : segments) {
    const double x0 = std::min(s[0][0], s[1][0]), x1 = std::max(s[0][0], s[1][0]);
    const double y0 = std::min(s[0][1], s[1][1]), y1 = std::max(s[0][1], s[1][1]);
    if (x1 < tile_box[0] || x0 > tile_box[2] || y1 < tile_box[1] || y0 > tile_box[3]) continue;
    insert_segment(w.mesh, s[0], s[1]);
  }
  for (size_t v = 0; v < w.mesh.size(); ++v) {
    if (!op.touches(w.mesh.x[v], w.mesh.y[v])) continue;
    w.mesh.z[v] = z_of(w.mesh.x[v], w.mesh.y[v], w.mesh.z[v]);
  }
}

// Writes the edited arrays back into the transform's terrain Geometry. Original vertices keep
// their exact float values unless their height changed.
void store(TileWork& w, osg::MatrixTransform& t) {
  const TileMesh& o = w.original;
  osg::Geometry* g = nullptr;
  osg::Geode* geode = t.getChild(0)->asGeode();
  for (unsigned i = 0; i < geode->getNumDrawables() && !g; ++i)
    if (geode->getDrawable(i)->getName() == kTerrainGeometryName) g = geode->getDrawable(i)->asGeometry();
  if (!g) g = geode->getDrawable(0)->asGeometry();
  const size_t n = w.mesh.size(), n0 = w.replaced ? 0 : o.vertex_count();
  auto* v = new osg::Vec3Array(unsigned(n));
  auto* uv = new osg::Vec2Array(unsigned(n));
  for (size_t i = 0; i < n; ++i) {
    if (i < n0) {
      const float z = float(w.mesh.z[i] - o.anchor[2]);
      (*v)[i].set(o.xyz[3 * i], o.xyz[3 * i + 1], w.mesh.z[i] == o.anchor[2] + double(o.xyz[3 * i + 2]) ? o.xyz[3 * i + 2] : z);
      if ((*v)[i].z() != o.xyz[3 * i + 2]) ++w.moved;
    } else {
      (*v)[i].set(float(w.mesh.x[i] - o.anchor[0]), float(w.mesh.y[i] - o.anchor[1]), float(w.mesh.z[i] - o.anchor[2]));
    }
    (*uv)[i].set(w.mesh.u[i], w.mesh.v[i]);
  }
  g->setVertexArray(v);
  if (!o.uv.empty()) g->setTexCoordArray(0, uv, osg::Array::BIND_PER_VERTEX);
  g->removePrimitiveSet(0, g->getNumPrimitiveSets());
  g->addPrimitiveSet(new osg::DrawElementsUInt(GL_TRIANGLES, w.mesh.tri.begin(), w.mesh.tri.end()));
  g->dirtyBound();
  w.added_triangles = w.mesh.tri.size() / 3 > o.indices.size() / 3 ? w.mesh.tri.size() / 3 - o.indices.size() / 3 : 0;
}

struct FileResult {
  Status status;
  std::map<TileKey, Box3> boxes;  // new local bounds of every rewritten transform
  std::map<int, size_t> tiles;
  size_t moved = 0, added = 0;
  double zlo = 1e300, zhi = -1e300;
  std::string sha_in, sha_out, sha_desc_in, sha_desc_out;
  bool unchanged = true;  // no transform of the file changed: the source file is kept as it is
};

struct Executor {
  const Plan& plan;
  const BuildOptions& opt;
  fs::path src, staging;
  std::vector<HeightOp> ops;
  std::map<size_t, std::unique_ptr<DeltaField>> deltas;  // per non-direct edit
  std::map<TileKey, TileWork> leaves;                    // phase 1 results
  std::map<TileKey, Box3> child_boxes;                   // rewritten, for parents' descriptors
  std::map<TileKey, std::pair<double, double>> child_z;  // world z range of a rewritten subtree
  // Boundaries each edit inserts, computed once: at the finest level the footprint and the
  // blend band's outer edge; coarser TINs follow only the footprint's own edge, which keeps their
  // triangle counts (and draw cost) close to the original. None for patches.
  std::vector<Segments> finest_segments, coarse_segments;
  std::set<size_t> skip;                                 // edits that are not height operators
  std::map<size_t, std::map<int, std::vector<ModelPiece>>> models;  // per model edit, per level
  std::map<size_t, std::map<TileKey, WorldMesh>> patches;            // per patch edit, per finest tile
  std::set<TileKey> patched;                                         // finest tiles a patch changed

  // A file of the source by its dataset-relative path; a symbolic link that leads out of the
  // source dataset is refused (a build must never read, and so never link, outside it).
  Result<fs::path> inside_source(const std::string& rel) const {
    std::error_code ec;
    const fs::path real = fs::canonical(src / rel, ec);
    if (ec) return Status::input_error((src / rel).string() + ": missing from the source dataset (" + ec.message() + ")");
    if (!path_within(real, src))
      return Status::input_error((src / rel).string() + ": a symbolic link to " + real.string() + ", outside the source dataset");
    return real;
  }
  Result<osg::ref_ptr<osg::Node>> read_source_node(const std::string& rel) const {
    auto p = inside_source(rel);
    if (!p.ok()) return p.status();
    auto n = read_node(*p);
    if (!n.ok()) return n.status();
    return n;
  }
  Result<TileDescriptor> read_source_descriptor(const std::string& rel) const {
    auto p = inside_source(rel);
    if (!p.ok()) return p.status();
    auto d = read_descriptor(*p);
    if (!d.ok()) return Status::input_error(d.status().message() + " (the descriptor of a tile the plan edits)");
    return d;
  }

  std::array<double, 4> tile_box(const TileKey& k, double margin) const {
    const TileGrid& g = plan.info.grid;
    return {g.min_x(k) - margin, g.min_y(k) - margin, g.max_x(k) + margin, g.max_y(k) + margin};
  }

  // Phase 1: every finest-level tile of the plan, edited in order; snapshots for propagation.
  Status leaves_phase() {
    std::map<TileKey, std::vector<size_t>> leaf_edits;
    std::map<TileKey, std::string> leaf_file;
    for (const PlanFile& f : plan.files)
      for (const PlanTile& t : f.tiles)
        if (t.key.level == plan.info.grid.leaf_level) leaf_edits[t.key] = t.edits, leaf_file[t.key] = f.path;
    std::map<std::string, osg::ref_ptr<osg::Node>> files;
    for (const auto& [k, path] : leaf_file)
      if (!files.count(path)) {
        auto n = read_source_node(path);
        if (!n.ok()) return n.status();
        files[path] = *n;
      }
    for (size_t i = 0; i < plan.edits.size(); ++i)
      if (plan.edits[i].propagate != "direct") deltas[i] = std::make_unique<DeltaField>();
    // Sequential over tiles in key order: deterministic, and leaves are cheap next to I/O.
    for (const auto& [k, edits] : leaf_edits) {
      auto ts = find_transforms(files[leaf_file[k]].get());
      auto it = ts.find(k.name());
      if (it == ts.end()) return Status::error(leaf_file[k] + ": transform " + k.name() + " not found (the plan does not match the dataset)");
      auto mesh = read_tile_mesh(*it->second);
      if (!mesh.ok()) return Status::error(leaf_file[k] + ": " + mesh.status().message());
      TileWork w = load_work(*mesh);
      const auto box = tile_box(k, 1e-9);
      for (size_t e : edits) {
        if (auto pt = patches.find(e); pt != patches.end()) {
          WorldMesh before = w.mesh;
          const WorldMesh& sculpt = pt->second.at(k);
          const std::array<double, 3> o{plan.edits[e].position[0], plan.edits[e].position[1], plan.edits[e].position[2]};
          if (triangle_set(sculpt, o) != triangle_set(w.mesh, o)) {
            // Repaired by construction: the tile's pieces were merged into one mesh; the
            // transform, its name and matrix, and the texture stay the dataset's own.
            w.mesh = sculpt;
            const double s = plan.info.grid.tile_size(k.level);
            for (size_t v = 0; v < w.mesh.size(); ++v) {
              w.mesh.u[v] = float((w.mesh.x[v] - plan.info.grid.min_x(k)) / s);
              w.mesh.v[v] = float((w.mesh.y[v] - plan.info.grid.min_y(k)) / s);
            }
            w.replaced = true;
            patched.insert(k);
          }
          deltas[e]->add_tile(k.x, k.y, before, w.mesh);
          continue;
        }
        if (skip.count(e)) continue;
        const bool snap = deltas.count(e) > 0;
        WorldMesh before;
        if (snap) before = w.mesh;
        edit_tile(w, finest_segments[e], ops[e], box, [&](double x, double y, double z) { return ops[e].apply(x, y, z); });
        if (snap) deltas[e]->add_tile(k.x, k.y, before, w.mesh);
      }
      leaves.emplace(k, std::move(w));
    }
    const TileGrid& g = plan.info.grid;
    for (auto& [e, d] : deltas) d->finish(g.tile_size(g.leaf_level), g.origin_x, g.origin_y);
    // Tile borders: a patch may move border vertices only where the neighbour across is patched
    // the same way; otherwise the neighbours would crack apart.
    for (const TileKey& k : patched) {
      const TileWork& w = leaves.at(k);
      const auto sq = tile_box(k, 0);
      auto side = [](const std::vector<std::array<int64_t, 3>>& pts, int which, const std::array<double, 4>& box) {
        std::vector<std::array<int64_t, 3>> s;
        const int64_t edge = std::llround((which == 0 ? box[0] : which == 1 ? box[2] : which == 2 ? box[1] : box[3]) * 1e4);
        for (const auto& p : pts)
          if ((which < 2 ? p[0] : p[1]) == edge) s.push_back(p);
        return s;
      };
      const auto now = border_set(w.mesh, sq), was = border_set(load_work(w.original).mesh, sq);
      const TileKey nb[4] = {{k.level, k.x - 1, k.y}, {k.level, k.x + 1, k.y}, {k.level, k.x, k.y - 1}, {k.level, k.x, k.y + 1}};
      for (int sd = 0; sd < 4; ++sd) {
        if (side(now, sd, sq) == side(was, sd, sq)) continue;
        auto it = leaves.find(nb[sd]);
        const auto nsq = tile_box(nb[sd], 0);
        if (it != leaves.end() && patched.count(nb[sd]) && side(border_set(it->second.mesh, nsq), sd ^ 1, nsq) == side(now, sd, sq))
          continue;
        return Status::error("patch moves border vertices of " + k.name() + " towards " + nb[sd].name() +
                             " without the same change there; keep tile borders fixed in the modelling tool, or extract and sculpt the neighbour too");
      }
    }
    return {};
  }

  FileResult file_job(const PlanFile& f) {
    FileResult r;
    const fs::path out = staging / f.path;
    auto node = read_source_node(f.path);
    r.sha_in = sha256_file(src / f.path);
    if (!node.ok()) {
      r.status = node.status();
      return r;
    }
    auto ts = find_transforms(node->get());
    for (const PlanTile& t : f.tiles) {
      auto it = ts.find(t.node);
      if (it == ts.end()) {
        r.status = Status::error(f.path + ": transform " + t.node + " not found (the plan does not match the dataset)");
        return r;
      }
      TileWork local;
      TileWork* w = nullptr;
      if (t.key.level == plan.info.grid.leaf_level) {
        w = &leaves.at(t.key);
      } else {
        auto mesh = read_tile_mesh(*it->second);
        if (!mesh.ok()) {
          r.status = Status::error(f.path + ": " + mesh.status().message());
          return r;
        }
        local = load_work(*mesh);
        w = &local;
        const auto box = tile_box(t.key, 1e-9);
        for (size_t e : t.edits) {
          if (skip.count(e)) continue;
          const PlanEdit& pe = plan.edits[e];
          if (pe.propagate == "direct" || !deltas.count(e))
            edit_tile(*w, coarse_segments[e], ops[e], box, [&](double x, double y, double z) { return ops[e].apply(x, y, z); });
          else
            edit_tile(*w, coarse_segments[e], ops[e], box, [&](double x, double y, double z) { return z + deltas.at(e)->sample(pe.propagate, x, y); });
        }
      }
      TileWork copy = *w;  // leaves are shared read-only between jobs
      const bool same = !copy.replaced && copy.mesh.size() == copy.original.vertex_count() && copy.mesh.tri == copy.original.indices &&
                        [&] {
                          for (size_t v = 0; v < copy.mesh.size(); ++v)
                            if (copy.mesh.z[v] != copy.original.anchor[2] + double(copy.original.xyz[3 * v + 2])) return false;
                          return true;
                        }();
      if (!same) r.unchanged = false;
      store(copy, *it->second);
      r.moved += copy.moved;
      r.added += copy.added_triangles;
      // Inserted models go into the tile's single Geode, one named Geometry per piece.
      osg::Geode* geode = it->second->getChild(0)->asGeode();
      const TileGrid& g = plan.info.grid;
      std::vector<osg::ref_ptr<osg::Geometry>> added;
      for (size_t e : t.edits) {
        auto m = models.find(e);
        if (m == models.end()) continue;
        auto lv = m->second.find(t.key.level);
        if (lv == m->second.end()) continue;  // coarser than min_level: bounds only
        for (auto& geom : pieces_in_tile(lv->second, t.key, g.min_x(t.key), g.min_y(t.key), g.max_x(t.key), g.max_y(t.key),
                                         copy.original.anchor, "r3dm-edit:" + plan.edits[e].id))
          added.push_back(geom);
      }
      pack_texture_atlas(added);
      if (!added.empty()) r.unchanged = false;
      for (auto& geom : added) {
        r.added += geom->getPrimitiveSet(0)->getNumIndices() / 3;
        geode->addDrawable(geom.get());
      }
      r.tiles[t.key.level] += 1;
      const Box3 b = geometry_bounds(*it->second);  // terrain and inserted models
      r.boxes[t.key] = b;
      r.zlo = std::min(r.zlo, copy.original.anchor[2] + b.min[2]);
      r.zhi = std::max(r.zhi, copy.original.anchor[2] + b.max[2]);
    }
    // Descriptor: own box, children's boxes (leaves here, or rewritten child files).
    auto desc = read_source_descriptor(plan.info.descriptor_path(f.key));
    if (!desc.ok()) {
      r.status = desc.status();
      return r;
    }
    r.sha_desc_in = sha256_file(src / plan.info.descriptor_path(f.key));
    const TileDescriptor original_desc = *desc;
    double zlo = desc->translate[2] + desc->bbox.min[2], zhi = desc->translate[2] + desc->bbox.max[2];
    if (auto b = r.boxes.find(f.key); b != r.boxes.end()) desc->bbox = b->second;
    zlo = std::min(zlo, desc->translate[2] + desc->bbox.min[2]);
    zhi = std::max(zhi, desc->translate[2] + desc->bbox.max[2]);
    for (DescriptorLevel& c : desc->children) {
      auto k = TileKey::parse(c.name);
      if (!k) continue;
      if (auto b = r.boxes.find(*k); b != r.boxes.end()) c.bbox = b->second;
      else if (auto cb = child_boxes.find(*k); cb != child_boxes.end()) c.bbox = cb->second;
      zlo = std::min(zlo, c.translate[2] + c.bbox.min[2]);
      zhi = std::max(zhi, c.translate[2] + c.bbox.max[2]);
      if (auto cz = child_z.find(*k); cz != child_z.end()) zlo = std::min(zlo, cz->second.first), zhi = std::max(zhi, cz->second.second);
    }
    r.zlo = zlo, r.zhi = zhi;
    // A file is kept as it was only if its descriptor (children's boxes) did not change either.
    // (descriptors print six decimals: compare at that precision)
    auto same_box = [](const Box3& a, const Box3& b) {
      for (int k = 0; k < 3; ++k)
        if (std::fabs(a.min[size_t(k)] - b.min[size_t(k)]) > 1e-5 || std::fabs(a.max[size_t(k)] - b.max[size_t(k)]) > 1e-5) return false;
      return true;
    };
    if (!same_box(desc->bbox, original_desc.bbox)) r.unchanged = false;
    for (size_t i = 0; i < desc->children.size(); ++i)
      if (!same_box(desc->children[i].bbox, original_desc.children[i].bbox)) r.unchanged = false;
    // The PagedLOD's bounding sphere follows the new geometry: the tile square, widened by
    // anything (an inserted model's triangles) that reaches past it, over the new height range.
    if (auto* plod = dynamic_cast<osg::PagedLOD*>(node->get())) {
      const TileGrid& g = plan.info.grid;
      double x0 = g.min_x(f.key), y0 = g.min_y(f.key), x1 = g.max_x(f.key), y1 = g.max_y(f.key);
      auto widen = [&](const std::array<double, 3>& t, const Box3& b) {
        x0 = std::min(x0, t[0] + b.min[0]), x1 = std::max(x1, t[0] + b.max[0]);
        y0 = std::min(y0, t[1] + b.min[1]), y1 = std::max(y1, t[1] + b.max[1]);
      };
      widen(desc->translate, desc->bbox);
      for (const DescriptorLevel& c : desc->children) widen(c.translate, c.bbox);
      const double radius = 0.5 * std::sqrt((x1 - x0) * (x1 - x0) + (y1 - y0) * (y1 - y0) + (zhi - zlo) * (zhi - zlo));
      const osg::Vec3d c = plod->getCenter();
      const bool square = x0 == g.min_x(f.key) && y0 == g.min_y(f.key) && x1 == g.max_x(f.key) && y1 == g.max_y(f.key);
      // (unwidened: keep synth's centre in x, y exactly)
      plod->setCenter(square ? osg::Vec3d(c.x(), c.y(), 0.5 * (zlo + zhi)) : osg::Vec3d(0.5 * (x0 + x1), 0.5 * (y0 + y1), 0.5 * (zlo + zhi)));
      plod->setRadius(float(radius));
      const float range = float(kLodRangeFactor * radius);
      for (unsigned i = 0; i < plod->getNumRanges(); ++i) {
        if (plod->getMaxRange(i) >= FLT_MAX) plod->setRange(i, range, FLT_MAX);
        else plod->setRange(i, 0.0f, range);
      }
    }
    if (r.unchanged) return r;  // e.g. a patch that changed nothing: keep the source bytes
    std::error_code ec;
    fs::create_directories(out.parent_path(), ec);
    if (Status s = write_node(**node, out); !s.ok()) {
      r.status = s;
      return r;
    }
    const fs::path dout = staging / plan.info.descriptor_path(f.key);
    if (Status s = write_descriptor(dout, *desc); !s.ok()) {
      r.status = s;
      return r;
    }
    r.sha_out = sha256_file(out);
    r.sha_desc_out = sha256_file(dout);
    return r;
  }
};

// The sculpted file split back: every Geometry goes to the tile named by itself, its Geode or
// the nearest enclosing node (extra groups, several Geodes, split Geometries are all fine);
// positions get the extract's origin back and are welded per tile.
// Geometry that is not terrain any more (a building modelled on top of the TIN) is a connected
// piece that does not reach the tile's border: it leaves the terrain and becomes a model piece.
std::vector<ModelPiece> split_new_geometry(WorldMesh& w, const std::array<double, 4>& sq) {
  const size_t n = w.size();
  std::vector<uint32_t> parent(n);
  for (size_t i = 0; i < n; ++i) parent[i] = uint32_t(i);
  auto find = [&](uint32_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  for (size_t t = 0; t + 2 < w.tri.size(); t += 3)
    for (int k = 1; k < 3; ++k) parent[find(w.tri[t + size_t(k)])] = find(w.tri[t]);
  const double eps = 1e-6 * (sq[2] - sq[0]);
  std::set<uint32_t> terrain;
  for (size_t v = 0; v < n; ++v)
    if (std::fabs(w.x[v] - sq[0]) < eps || std::fabs(w.x[v] - sq[2]) < eps || std::fabs(w.y[v] - sq[1]) < eps || std::fabs(w.y[v] - sq[3]) < eps)
      terrain.insert(find(uint32_t(v)));
  std::map<uint32_t, ModelPiece> pieces;
  std::vector<uint32_t> keep;
  for (size_t t = 0; t + 2 < w.tri.size(); t += 3) {
    const uint32_t c = find(w.tri[t]);
    if (terrain.count(c) || terrain.empty()) {
      keep.insert(keep.end(), {w.tri[t], w.tri[t + 1], w.tri[t + 2]});
      continue;
    }
    ModelPiece& p = pieces[c];
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = w.tri[t + size_t(k)];
      p.tri.push_back(uint32_t(p.xyz.size() / 3));
      p.xyz.insert(p.xyz.end(), {w.x[v], w.y[v], w.z[v]});
    }
  }
  w.tri.swap(keep);
  std::vector<ModelPiece> out;
  for (auto& [c, p] : pieces) {
    p.state = new osg::StateSet;
    out.push_back(std::move(p));
  }
  return out;
}

Status load_patch(const Plan& plan, size_t index, std::map<TileKey, WorldMesh>& out) {
  const PlanEdit& e = plan.edits[index];
  auto node = read_model(e.model_file);
  if (!node.ok()) return node.status();
  struct Split : osg::NodeVisitor {
    Split() : osg::NodeVisitor(TRAVERSE_ALL_CHILDREN) {}
    void apply(osg::Geode& g) override {
      for (unsigned i = 0; i < g.getNumDrawables(); ++i)
        if (osg::Geometry* geom = g.getDrawable(i)->asGeometry()) take(*geom, g);
    }
    void take(osg::Geometry& geom, osg::Geode& g) {
      std::optional<TileKey> k = TileKey::find_in(geom.getName(), leaf);
      if (!k) k = TileKey::find_in(g.getName(), leaf);
      for (auto it = getNodePath().rbegin(); !k && it != getNodePath().rend(); ++it) k = TileKey::find_in((*it)->getName(), leaf);
      if (!k) return;
      const auto* v = dynamic_cast<const osg::Vec3Array*>(geom.getVertexArray());
      if (!v) return;
      const osg::Matrixd m = osg::computeLocalToWorld(getNodePath());
      WorldMesh& w = (*out)[*k];
      auto& weld = welds[*k];
      std::vector<uint32_t> map(v->size());
      for (size_t i = 0; i < v->size(); ++i) {
        const osg::Vec3d p = osg::Vec3d((*v)[i]) * m;
        const std::array<double, 3> q{p.x() + origin[0], p.y() + origin[1], p.z() + origin[2]};
        auto [it, fresh] = weld.emplace(q, uint32_t(w.size()));
        if (fresh) w.add(q[0], q[1], q[2], 0, 0);
        map[i] = it->second;
      }
      const std::vector<uint32_t> tris = triangle_indices(geom);
      for (size_t t = 0; t + 2 < tris.size(); t += 3) {
        const uint32_t a = map[tris[t]], b = map[tris[t + 1]], c = map[tris[t + 2]];
        if (a != b && b != c && a != c) w.tri.insert(w.tri.end(), {a, b, c});  // welding may collapse some
      }
    }
    int leaf = 0;
    std::array<double, 3> origin{};
    std::map<TileKey, WorldMesh>* out = nullptr;
    std::map<TileKey, std::map<std::array<double, 3>, uint32_t>> welds;
  } split;
  split.leaf = plan.info.grid.leaf_level;
  split.origin = e.position;
  split.out = &out;
  (*node)->accept(split);
  for (const auto& t : e.tiles_per_level.back())
    if (!out.count(t)) return Status::error(e.model_file + ": no geometry for tile " + t.name());
  // Counter-clockwise seen from above, as the dataset's TINs (some exporters flip faces).
  for (auto& [k, w] : out)
    for (size_t t = 0; t + 2 < w.tri.size(); t += 3) {
      const uint32_t a = w.tri[t], b = w.tri[t + 1], c = w.tri[t + 2];
      if ((w.x[b] - w.x[a]) * (w.y[c] - w.y[a]) - (w.y[b] - w.y[a]) * (w.x[c] - w.x[a]) < 0) std::swap(w.tri[t + 1], w.tri[t + 2]);
    }
  return {};
}

}  // namespace

Result<BuildSummary> build(const Plan& plan, const BuildOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  std::error_code ec;
  // The real source folder: every read and every link is checked to stay inside it.
  const fs::path src = fs::canonical(plan.dataset, ec);
  if (ec) return Status::input_error(plan.dataset + ": cannot open the source dataset: " + ec.message());
  if (opt.out.empty()) return Status::error("--out is required");
  if (path_within(opt.out, src)) return Status::input_error(opt.out.string() + ": the output must not be inside the source dataset " + src.string());
  if (path_within(src, opt.out)) return Status::input_error(opt.out.string() + ": the output must not contain the source dataset " + src.string());
  OutputDirOptions dir_options;
  dir_options.wait = opt.wait;
  dir_options.note = opt.note;
  dir_options.protect = {src};
  auto outdir = OutputDir::open(opt.out, dir_options);
  if (!outdir.ok()) return outdir.status();
  BuildSummary sum;
  sum.recovered = (*outdir)->recovered();
  if (fs::exists(opt.out, ec) && !fs::exists(opt.out / "r3dm-edit.lock", ec))
    return Status::input_error(opt.out.string() + ": exists and is not an r3dm-edit build output (no r3dm-edit.lock); choose another --out");
  Executor x{plan, opt, src, (*outdir)->staging(), {}, {}, {}, {}, {}, {}, {}, {}, {}};
  for (const PlanEdit& e : plan.edits) {
    x.ops.push_back(make_op(e));
    const bool inserts = e.kind == "flatten" || e.kind == "offset";
    x.finest_segments.push_back(inserts ? boundary_segments(rings_of(e), e.blend) : Segments{});
    x.coarse_segments.push_back(inserts ? boundary_segments(rings_of(e), 0.0) : Segments{});
  }
  // Models: placed once, then one simplified copy per coarser level down to min_level.
  for (size_t i = 0; i < plan.edits.size(); ++i) {
    const PlanEdit& e = plan.edits[i];
    if (e.kind != "model") continue;
    x.skip.insert(i);  // not a height operator
    auto pieces = load_model_pieces(e.model_file, e.placement);
    if (!pieces.ok()) return Status::error("model '" + e.id + "': " + pieces.status().message());
    auto& levels = x.models[i];
    levels[plan.info.grid.leaf_level] = std::move(*pieces);
    for (int L = plan.info.grid.leaf_level - 1; L >= e.min_level; --L) {
      const double err = e.simplify_error > 0 ? e.simplify_error * std::ldexp(1.0, plan.info.grid.leaf_level - L) : plan.info.resolution(L);
      levels[L] = simplify_pieces(levels[L + 1], e.simplify_ratio, err);
    }
  }
  for (size_t i = 0; i < plan.edits.size(); ++i) {
    if (plan.edits[i].kind != "patch") continue;
    if (Status s = load_patch(plan, i, x.patches[i]); !s.ok()) return s;
    // New geometry goes the model path: placed at the finest level, simplified per coarser level
    // while it is larger than about a texel there.
    std::vector<ModelPiece> fresh;
    const TileGrid& grid = plan.info.grid;
    for (auto& [k, w] : x.patches[i])
      for (ModelPiece& p : split_new_geometry(w, x.tile_box(k, 0))) {
        // Each triangle stays in a patched tile: the one under its centroid, else its own.
        for (size_t t = 0; t + 2 < p.tri.size(); t += 3) {
          double cx = 0, cy = 0;
          for (int c = 0; c < 3; ++c) cx += p.xyz[3 * p.tri[t + size_t(c)]] / 3, cy += p.xyz[3 * p.tri[t + size_t(c)] + 1] / 3;
          const TileKey under = grid.key_at(grid.leaf_level, cx, cy);
          p.owner.push_back(x.patches[i].count(under) ? under : k);
        }
        fresh.push_back(std::move(p));
      }
    if (fresh.empty()) continue;
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    for (const ModelPiece& p : fresh)
      for (size_t v = 0; v < p.xyz.size(); v += 3)
        for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p.xyz[v + size_t(k)]), hi[k] = std::max(hi[k], p.xyz[v + size_t(k)]);
    const double size = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
    auto& levels = x.models[i];
    const int leaf = plan.info.grid.leaf_level;
    levels[leaf] = std::move(fresh);
    for (int L = leaf - 1; L >= plan.info.root_level && size >= plan.info.resolution(L); --L)
      levels[L] = simplify_pieces(levels[L + 1], 0.5, plan.info.resolution(L));
  }
  if (Status s = x.leaves_phase(); !s.ok()) return s;

  std::set<std::string> rewritten{"dataset.xml", "r3dm-edit.lock"};
  for (const PlanFile& f : plan.files) {
    rewritten.insert(f.path);
    rewritten.insert(plan.info.descriptor_path(f.key));
  }
  // Untouched files: hard links into the staging tree.
  LinkCounts links;
  if (Status s = link_untouched(src, x.staging, rewritten, links); !s.ok()) return s;
  // Rewritten files, finest file level first (a descriptor lists its children's new boxes).
  LockHashes hashes;  // path -> source and output SHA-256
  size_t done = 0;
  double zlo = plan.info.extent.min[2], zhi = plan.info.extent.max[2];
  std::mutex mu;
  for (int L = plan.info.grid.leaf_level - 1; L >= plan.info.root_level; --L) {
    std::vector<const PlanFile*> jobs;
    for (const PlanFile& f : plan.files)
      if (f.key.level == L) jobs.push_back(&f);
    std::vector<FileResult> results(jobs.size());
    std::atomic<size_t> next{0};
    auto worker = [&] {
      for (size_t i; (i = next.fetch_add(1)) < jobs.size();) {
        results[i] = x.file_job(*jobs[i]);
        std::lock_guard<std::mutex> lock(mu);
        ++done;
        if (opt.progress) opt.progress("build", done, plan.files.size());
        if (opt.after_file) opt.after_file(done);
      }
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < std::min<int>(opt.jobs, int(jobs.size())); ++t) pool.emplace_back(worker);
    worker();
    for (auto& t : pool) t.join();
    for (size_t i = 0; i < jobs.size(); ++i) {
      FileResult& r = results[i];
      if (!r.status.ok()) return r.status;
      if (r.unchanged) {
        for (const std::string& rel : {jobs[i]->path, plan.info.descriptor_path(jobs[i]->key)}) {
          auto from = x.inside_source(rel);
          if (!from.ok()) return from.status();
          if (Status s = link_or_copy(*from, x.staging / rel, links); !s.ok()) return s;
        }
        r.sha_out = r.sha_in;
        r.sha_desc_out = r.sha_desc_in = sha256_file(src / plan.info.descriptor_path(jobs[i]->key));
      }
      for (const auto& [k, b] : r.boxes) x.child_boxes[k] = b;
      x.child_z[jobs[i]->key] = {r.zlo, r.zhi};
      for (const auto& [lv, n] : r.tiles) sum.tiles_per_level[lv] += n;
      sum.vertices_moved += r.moved;
      sum.triangles_added += r.added;
      zlo = std::min(zlo, r.zlo), zhi = std::max(zhi, r.zhi);
      hashes[jobs[i]->path] = {r.sha_in, r.sha_out};
      hashes[plan.info.descriptor_path(jobs[i]->key)] = {r.sha_desc_in, r.sha_desc_out};
    }
  }
  sum.files_rewritten = plan.files.size();
  DatasetInfo info = plan.info;
  info.extent.min[2] = zlo;
  info.extent.max[2] = zhi;
  if (Status s = write_dataset_info(x.staging / "dataset.xml", info); !s.ok()) return s;
  sum.files_linked = links.linked, sum.files_copied = links.copied;
  const std::string lock = lock_file_json(plan, src, x.staging, hashes);
  if (Status s = write_file_atomic(x.staging / "r3dm-edit.lock", lock); !s.ok()) return s;
  if (Status s = (*outdir)->publish(true); !s.ok()) return s;
  sum.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sum;
}

}  // namespace r3dm
