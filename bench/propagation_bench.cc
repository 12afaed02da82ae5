// Propagation queries per second: linear (the seed's brute force), nearest (nanoflann kd-tree),
// raycast (2-D bucket grid point location in the finest TINs), and OSG's LineSegmentIntersector
// over a KdTree (what an OSG user would reach for); then the airfield build against a bare osgDB
// read + write of exactly the files it rewrites.
//
//   build/bench/propagation_bench [DATASET_DIR]   (default: synthesizes the demo dataset)
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <osg/KdTree>
#include <osgUtil/IntersectionVisitor>
#include <osgUtil/LineSegmentIntersector>
#include <random>

#include "bench/bench_util.h"
#include "compiler/resolve.h"
#include "compiler/validate.h"
#include "runtime/executor.h"
#include "runtime/kernels/propagate.h"
#include "runtime/synth/synth.h"
#include "runtime/tile_io.h"

using namespace r3dm;
namespace fs = std::filesystem;
using bench::Clock;

int main(int argc, char** argv) {
  const fs::path tmp = fs::temp_directory_path() / "r3dm-prop-bench";
  fs::remove_all(tmp);
  fs::path ds = argc > 1 ? fs::path(argv[1]) : tmp / "demo";
  if (argc <= 1) {
    SynthOptions o;
    o.out = ds;
    o.jobs = 2;
    if (!synth(o).ok()) return 1;
  }
  auto d = Dataset::open(ds);
  // The finest tiles of one level-13 tile (16 leaf tiles, 256 m x 256 m), before and after a
  // 2 m offset over all of them.
  const TileGrid& g = d->info.grid;  // the level-13 tile at the centre of the data
  const TileKey area =
      g.key_at(g.leaf_level - 2, 0.5 * (d->info.extent.min[0] + d->info.extent.max[0]),
               0.5 * (d->info.extent.min[1] + d->info.extent.max[1]));
  DeltaField field;
  (void)0;
  osg::ref_ptr<osg::Group> scene = new osg::Group;
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  size_t verts = 0;
  for (int i = 0; i < 4; ++i) {
    const TileKey f = area.child(i);
    auto n = read_node(d->file(f));
    if (!n.ok()) continue;
    for (int j = 0; j < 4; ++j) {
      const TileKey leaf = f.child(j);
      auto ts = find_transforms(n->get());
      if (!ts.count(leaf.name())) continue;
      auto m = read_tile_mesh(*ts[leaf.name()]);
      WorldMesh before, after;
      for (size_t v = 0; v < m->vertex_count(); ++v) {
        const double x = m->anchor[0] + m->xyz[3 * v], y = m->anchor[1] + m->xyz[3 * v + 1],
                     z = m->xyz[3 * v + 2];
        before.add(x, y, z, 0, 0);
        after.add(x, y, z + 2.0 + 0.001 * (x - m->anchor[0]), 0, 0);
        x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
      }
      before.tri = after.tri = m->indices;
      verts += m->vertex_count();
      field.add_tile(leaf.x, leaf.y, before, after);
      scene->addChild(ts[leaf.name()]);
    }
  }
  field.finish(d->info.grid.tile_size(d->info.grid.leaf_level), d->info.grid.origin_x,
               d->info.grid.origin_y);
  osg::ref_ptr<osg::KdTreeBuilder> kd = new osg::KdTreeBuilder;
  scene->accept(*kd);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(x0 + 0.01, x1 - 0.01), uy(y0 + 0.01, y1 - 0.01);
  std::vector<std::array<double, 2>> q(200000);
  for (auto& p : q) p = {ux(rng), uy(rng)};
  auto rate = [&](const char* name, size_t n, auto fn) {
    double sink = 0;
    const auto t0 = Clock::now();
    for (size_t i = 0; i < n; ++i) sink += fn(q[i][0], q[i][1]);
    const double s = bench::since(t0), r = double(n) / s;
    std::printf("  %-34s %12.0f queries/s  (checksum %.3f)\n", name, r, sink / double(n));
    return r;
  };
  std::printf("propagation queries over %zu finest vertices (%zu leaf tiles of %s):\n", verts,
              size_t(scene->getNumChildren()), ds.string().c_str());
  const double lin = rate("linear (brute force, the seed's)", 2000,
                          [&](double x, double y) { return field.linear(x, y); });
  const double nn = rate("nearest (nanoflann kd-tree)", q.size(),
                         [&](double x, double y) { return field.nearest(x, y); });
  const double rc = rate("raycast (2-D grid point location)", q.size(),
                         [&](double x, double y) { return field.raycast(x, y); });
  const double osgr = rate("OSG LineSegmentIntersector+KdTree", 20000, [&](double x, double y) {
    osg::ref_ptr<osgUtil::LineSegmentIntersector> li =
        new osgUtil::LineSegmentIntersector(osg::Vec3d(x, y, 1e4), osg::Vec3d(x, y, -1e4));
    osgUtil::IntersectionVisitor iv(li.get());
    scene->accept(iv);
    return li->containsIntersections() ? li->getFirstIntersection().getWorldIntersectPoint().z()
                                       : 0.0;
  });
  std::printf(
      "ratios: raycast / OSG intersector %.1fx, raycast / linear %.0fx, nearest / linear %.0fx\n",
      rc / osgr, rc / lin, nn / lin);

  // Build time of the airfield example against a bare read + write of the same files.
  Diagnostics diags;
  Manifest m;
  const fs::path manifest = fs::path(R3DM_BENCH_SOURCE_DIR) / "edits/airfield.toml";
  if (!load_manifest(manifest.string(), {}, diags, m)) return 1;
  auto plan = resolve(m, ds.string(), diags);
  if (!plan) return 1;
  BuildOptions bo;
  bo.out = tmp / "edited";
  bo.jobs = 1;
  auto t0 = Clock::now();
  if (!build(*plan, bo).ok()) return 1;
  const double tb = bench::since(t0);
  fs::create_directories(tmp / "bare");
  t0 = Clock::now();
  for (const PlanFile& f : plan->files) {
    auto n = read_node(ds / f.path);
    write_node(**n,
               tmp / "bare" / (std::to_string(&f - plan->files.data()) + "." + plan->info.format));
  }
  const double tr = bench::since(t0);
  std::printf(
      "airfield build (-j1, %zu files rewritten): %.3f s; bare osgDB read + write of those files: "
      "%.3f s; ratio %.2f\n",
      plan->files.size(), tb, tr, tb / tr);
  fs::remove_all(tmp);
  return 0;
}
