// The seed's Table 4.1, measured: triangles, vertices, drawables and state sets per level,
// original vs edited, for the airfield example on the demo dataset and for the real Part-Dieu
// tower inserted into the Autzen dataset; then meshoptimizer vs osgUtil::Simplifier at equal
// triangle targets (time and geometric error).
//
//   build/bench/model_bench
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <osg/Geode>
#include <osg/Geometry>
#include <osg/Notify>
#include <osg/TriangleIndexFunctor>
#include <osgUtil/Simplifier>
#include <set>

#include "bench/bench_util.h"
#include "compiler/resolve.h"
#include "compiler/validate.h"
#include "runtime/executor.h"
#include "runtime/kernels/simplify.h"
#include "runtime/model_io.h"
#include "runtime/synth/synth.h"
#include "runtime/tile_io.h"

using namespace r3dm;
namespace fs = std::filesystem;
using bench::Clock;

struct TableRow {
  size_t triangles = 0, vertices = 0, drawables = 0;
  std::set<const osg::StateSet*> states;
};

std::map<int, TableRow> stats(const fs::path& ds, std::vector<osg::ref_ptr<osg::Node>>& keep) {
  std::map<int, TableRow> out;
  for (const auto& e : fs::recursive_directory_iterator(ds)) {
    if (e.path().extension() != ".osgb" && e.path().extension() != ".ive") continue;
    auto n = read_node(e.path());
    if (!n.ok()) continue;
    keep.push_back(*n);
    for (osg::MatrixTransform* t : find_transforms_all(n->get())) {
      auto k = TileKey::parse(t->getName());
      if (!k) continue;
      TableRow& s = out[k->level];
      const MeshCounts c = count_meshes(t);
      s.triangles += c.triangles, s.vertices += c.vertices, s.drawables += c.geometries;
      osg::Geode* g = t->getChild(0)->asGeode();
      for (unsigned i = 0; i < g->getNumDrawables(); ++i)
        if (g->getDrawable(i)->getStateSet()) s.states.insert(g->getDrawable(i)->getStateSet());
    }
  }
  return out;
}

void table(const char* title, const fs::path& a, const fs::path& b) {
  std::vector<osg::ref_ptr<osg::Node>> keep;
  auto sa = stats(a, keep), sb = stats(b, keep);
  std::printf(
      "\n%s\n level | triangles orig -> edited (+%%) | vertices orig -> edited | drawables | state "
      "sets\n",
      title);
  for (const auto& [L, s] : sa) {
    const TableRow& t = sb[L];
    std::printf(" %5d | %8zu -> %8zu (%+6.1f%%) | %8zu -> %8zu | %5zu -> %5zu | %5zu -> %5zu\n", L,
                s.triangles, t.triangles,
                100.0 * (double(t.triangles) - double(s.triangles)) /
                    double(std::max<size_t>(1, s.triangles)),
                s.vertices, t.vertices, s.drawables, t.drawables, s.states.size(), t.states.size());
  }
}

bool build_manifest(const fs::path& manifest, const fs::path& ds, const fs::path& out) {
  Diagnostics d;
  Manifest m;
  if (!load_manifest(manifest.string(), {}, d, m))
    return std::fputs(d.render().c_str(), stderr), false;
  auto p = resolve(m, ds.string(), d);
  if (!p) return std::fputs(d.render().c_str(), stderr), false;
  BuildOptions o;
  o.out = out;
  o.jobs = 2;
  auto r = build(*p, o);
  if (!r.ok()) std::fprintf(stderr, "%s\n", r.status().message().c_str());
  return r.ok();
}

// Mean and max distance from the original vertices to the simplified triangles (brute force).
std::pair<double, double> error(const std::vector<float>& points, const std::vector<float>& xyz,
                                const std::vector<uint32_t>& simplified) {
  auto dist2 = [&](const float* p, uint32_t a, uint32_t b, uint32_t c) {
    // Distance to the triangle: min over its plane projection (if inside) and its edges.
    osg::Vec3d P(p[0], p[1], p[2]), A(xyz[3 * a], xyz[3 * a + 1], xyz[3 * a + 2]),
        B(xyz[3 * b], xyz[3 * b + 1], xyz[3 * b + 2]),
        C(xyz[3 * c], xyz[3 * c + 1], xyz[3 * c + 2]);
    auto seg = [](const osg::Vec3d& q, const osg::Vec3d& u, const osg::Vec3d& v) {
      const osg::Vec3d d = v - u;
      const double t = std::clamp(((q - u) * d) / std::max(1e-12, d * d), 0.0, 1.0);
      return (u + d * t - q).length2();
    };
    double best = std::min({seg(P, A, B), seg(P, B, C), seg(P, C, A)});
    osg::Vec3d n = (B - A) ^ (C - A);
    if (n.length2() > 1e-18) {
      n.normalize();
      const double h = (P - A) * n;
      const osg::Vec3d Q = P - n * h;
      const double w0 = ((B - Q) ^ (C - Q)) * n, w1 = ((C - Q) ^ (A - Q)) * n,
                   w2 = ((A - Q) ^ (B - Q)) * n;
      if (w0 >= 0 && w1 >= 0 && w2 >= 0) best = std::min(best, h * h);
    }
    return best;
  };
  double sum = 0, mx = 0;
  const size_t n = points.size() / 3;
  for (size_t v = 0; v < n; ++v) {
    double best = 1e300;
    for (size_t t = 0; t + 2 < simplified.size(); t += 3)
      best = std::min(best,
                      dist2(&points[3 * v], simplified[t], simplified[t + 1], simplified[t + 2]));
    sum += std::sqrt(best), mx = std::max(mx, std::sqrt(best));
  }
  return {sum / double(n), mx};
}

void compare_simplifiers(const char* name, const std::vector<float>& xyz,
                         const std::vector<uint32_t>& idx) {
  std::printf("\nsimplifier comparison: %s (%zu triangles)\n", name, idx.size() / 3);
  std::printf(
      " target | meshoptimizer: tris  ms     mean/max error m | osgUtil::Simplifier: tris  ms     "
      "mean/max error m | speed ratio\n");
  for (double ratio : {0.5, 0.25, 0.1}) {
    const size_t target = std::max<size_t>(4, size_t(double(idx.size() / 3) * ratio));
    auto t0 = Clock::now();
    const auto mo = simplify_triangles(xyz, idx, target, 1e3f);
    const double tm = bench::since(t0);
    osg::ref_ptr<osg::Geometry> g = new osg::Geometry;
    auto* v = new osg::Vec3Array;
    for (size_t i = 0; i < xyz.size(); i += 3)
      v->push_back(osg::Vec3(xyz[i], xyz[i + 1], xyz[i + 2]));
    g->setVertexArray(v);
    g->addPrimitiveSet(new osg::DrawElementsUInt(GL_TRIANGLES, idx.begin(), idx.end()));
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(g.get());
    osgUtil::Simplifier s(ratio);
    t0 = Clock::now();
    geode->accept(s);
    const double to = bench::since(t0);
    const MeshCounts oc = count_meshes(geode.get());
    // The OSG result has its own vertex array: measure against the original vertices.
    std::vector<float> oxyz;
    std::vector<uint32_t> oidx;
    osg::Geometry* og = geode->getDrawable(0)->asGeometry();
    for (const osg::Vec3& q : *static_cast<osg::Vec3Array*>(og->getVertexArray()))
      oxyz.insert(oxyz.end(), {q.x(), q.y(), q.z()});
    const uint32_t base = 0;
    struct C {
      std::vector<uint32_t>* o;
      uint32_t b;
      void operator()(unsigned a, unsigned bb, unsigned c) {
        o->insert(o->end(), {a + b, bb + b, c + b});
      }
    };
    osg::TriangleIndexFunctor<C> f;
    f.o = &oidx;
    f.b = base;
    og->accept(f);
    const auto em = error(xyz, xyz, mo);
    const auto eo = error(xyz, oxyz, oidx);
    std::printf(" %5.0f%% | %19zu %6.1f %8.3f / %7.3f | %25zu %6.1f %8.3f / %7.3f | %6.0fx\n",
                ratio * 100, mo.size() / 3, tm * 1e3, em.first, em.second, oc.triangles, to * 1e3,
                eo.first, eo.second, to / std::max(1e-9, tm));
  }
}

int main() {
  osg::setNotifyLevel(osg::WARN);
  const fs::path tmp = fs::temp_directory_path() / "r3dm-model-bench";
  fs::remove_all(tmp);
  const fs::path src = R3DM_BENCH_SOURCE_DIR;
  SynthOptions o;
  o.out = tmp / "demo";
  o.jobs = 2;
  if (!synth(o).ok()) return 1;
  if (!build_manifest(src / "edits/airfield.toml", o.out, tmp / "airfield")) return 1;
  table(
      "airfield example on the demo dataset (flatten runway + hill + apron, offset embankment, "
      "tower with clear_footprint)",
      o.out, tmp / "airfield");

  const fs::path shared = R3DM_SHARED_DATA;
  if (fs::exists(shared / "autzen/autzen_trim_dsm_3ft.tif") &&
      fs::exists(shared / "part_dieu/tour_part_dieu_0.obj")) {
    SynthOptions a;
    a.out = tmp / "autzen";
    a.dem = (shared / "autzen/autzen_trim_dsm_3ft.tif").string();
    a.ortho = (shared / "autzen/autzen_ortho_clip_1ft.tif").string();
    a.jobs = 2;
    if (!synth(a).ok()) return 1;
    fs::create_directories(tmp / "m");
    fs::copy_file(shared / "part_dieu/tour_part_dieu_0.obj", tmp / "m/tower.obj");
    std::ofstream(tmp / "m/pd.toml")
        << "schema_version = 1\ncrs = \"EPSG:2994\"\n\n[[edit]]\nid = \"part-dieu\"\nkind = "
           "\"model\"\n"
           "source = \"tower.obj\"\nposition = [636600.0, 849230.0, \"terrain\"]\nanchor = "
           "\"base-center\"\n"
           "heading = 90.0\n\n[edit.clear_footprint]\nheight = \"median\"\nblend = 5.0\n";
    if (!build_manifest(tmp / "m/pd.toml", a.out, tmp / "autzen-pd")) return 1;
    table("Part-Dieu tower (1176 faces, 158 m) inserted into the Autzen dataset", a.out,
          tmp / "autzen-pd");
    auto node = read_model((shared / "part_dieu/tour_part_dieu_0.obj").string());
    std::vector<float> xyz;
    std::vector<uint32_t> idx;
    struct Grab : osg::NodeVisitor {
      std::vector<float>* xyz;
      std::vector<uint32_t>* idx;
      Grab() : osg::NodeVisitor(TRAVERSE_ALL_CHILDREN) {}
      void apply(osg::Geometry& g) override {
        const uint32_t base = uint32_t(xyz->size() / 3);
        for (const osg::Vec3& q : *static_cast<osg::Vec3Array*>(g.getVertexArray()))
          xyz->insert(xyz->end(), {q.x(), q.y(), q.z()});
        struct C {
          std::vector<uint32_t>* o;
          uint32_t b;
          void operator()(unsigned a, unsigned bb, unsigned c) {
            o->insert(o->end(), {a + b, bb + b, c + b});
          }
        };
        osg::TriangleIndexFunctor<C> f;
        f.o = idx;
        f.b = base;
        g.accept(f);
      }
    } grab;
    grab.xyz = &xyz;
    grab.idx = &idx;
    (*node)->accept(grab);
    compare_simplifiers("Part-Dieu tower LOD0", xyz, idx);
  }
  // A terrain mesh: the finest tiles of the demo dataset around its centre, merged.
  {
    auto d = Dataset::open(o.out);
    std::vector<float> xyz;
    std::vector<uint32_t> idx;
    const TileKey f = d->info.grid.key_at(14, 537088, 6475264);
    auto n = read_node(d->file(f));
    for (int i = 0; i < 4; ++i) {
      auto m = read_tile_mesh(*find_transforms(n->get()).at(f.child(i).name()));
      const uint32_t base = uint32_t(xyz.size() / 3);
      for (size_t v = 0; v < m->vertex_count(); ++v)
        xyz.insert(xyz.end(),
                   {float(m->anchor[0] - 537088 + m->xyz[3 * v]),
                    float(m->anchor[1] - 6475264 + m->xyz[3 * v + 1]), m->xyz[3 * v + 2]});
      for (uint32_t t : m->indices) idx.push_back(t + base);
    }
    compare_simplifiers("demo terrain, 4 finest tiles", xyz, idx);
  }
  fs::remove_all(tmp);
  return 0;
}
