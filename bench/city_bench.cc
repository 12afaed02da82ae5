// Edits at city density (issue 13): synth raises 1000 building blobs on the procedural 1 km demo
// terrain (runtime/synth/buildings.h); the first N footprints are flattened (height "min", blend
// 2 m) for N = 10, 100, 1000. For each N, in one run: build time against a bare osgDB read +
// write of the rewritten files, time per edit, triangles per level of the rewritten tiles
// (edited / source), and per level the worst vertical deviation of that level's surface from
// the finest edited surface, at the finest vertices under the edited tiles (source: the same
// measure on the source, and the level's own bound tin_error x sample spacing).
//
//   build/bench/city_bench [JOBS] [N...]
// Targets (issue 13): build <= 3x bare I/O at 1000 edits; time per edit within 2x from 10 to
// 1000; triangles per level <= 1.05x; each level within its bound.
#include <chrono>
#include <climits>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>

#include "bench/bench_util.h"
#include "runtime/dataset.h"
#include "runtime/exec/tile_work.h"
#include "runtime/executor.h"
#include "runtime/inspect.h"
#include "runtime/kernels/height_grid.h"
#include "runtime/kernels/tin_locator.h"
#include "runtime/synth/synth.h"
#include "runtime/tile_io.h"

using namespace r3dm;
namespace fs = std::filesystem;
using bench::Clock;
using bench::plan_of;
using bench::since;

namespace {

using Ring = std::vector<std::array<double, 2>>;

std::string blend_text() {
  return std::getenv("R3DM_CITY_BLEND") ? std::getenv("R3DM_CITY_BLEND") : "2.0";
}

std::string manifest(const std::vector<Ring>& rings, size_t n) {
  std::ostringstream o;
  o << "schema_version = 1\ncrs = \"EPSG:3006+5613\"\n";
  for (size_t i = 0; i < n && i < rings.size(); ++i) {
    o << "\n[[edit]]\nid = \"b" << i
      << "\"\nkind = \"flatten\"\nheight = \"min\"\nblend = " << blend_text()
      << "\n\n[edit.footprint]\npolygon = [";
    for (size_t v = 0; v < rings[i].size(); ++v)
      o << (v ? ", [" : "[") << format_fixed(rings[i][v][0], 3) << ", "
        << format_fixed(rings[i][v][1], 3) << "]";
    o << "]\n";
  }
  return o.str();
}

// One tile's terrain in world coordinates, and its surface.
struct WorldTin {
  WorldMesh mesh;
  std::unique_ptr<MeshSurface> surface;
};

// Every terrain transform the plan rewrites, read from `root` (the source or the output).
using Tiles = std::map<TileKey, std::unique_ptr<WorldTin>>;
Tiles read_tiles(const Plan& p, const fs::path& root) {
  Tiles out;
  for (const PlanFile& f : p.files) {
    auto node = read_node(root / f.path);
    if (!node.ok()) continue;
    auto ts = find_transforms(node->get());
    for (const PlanTile& t : f.tiles) {
      auto it = ts.find(t.node);
      if (it == ts.end()) continue;
      auto m = read_tile_mesh(*it->second);
      if (!m.ok()) continue;
      auto w = std::make_unique<WorldTin>();
      w->mesh = exec::load_work(*m).mesh;
      w->surface = std::make_unique<MeshSurface>(w->mesh);
      out[t.key] = std::move(w);
    }
  }
  return out;
}

struct LevelFigures {
  size_t tris = 0;
  double worst = 0;  // metres, over the finest vertices under the edited tiles
  double sq = 0;     // sum of squared deviations, and their count: the RMS
  size_t n = 0;
  std::array<double, 4> at{};  // where the worst is: x, y, the level's height, the reference's
  void add(double d, const std::array<double, 4>& where) {
    if (d > worst) worst = d, at = where;
    sq += d * d, ++n;
  }
  double rms() const { return n ? std::sqrt(sq / double(n)) : 0.0; }
};

// Per level: triangles of the rewritten tiles, and the worst |level surface - finest surface|
// at the finest vertices (the finest level's own figure is 0 by definition).
struct SampleFigures {
  LevelFigures all, away;
};
std::map<int, SampleFigures> grid_figures(const Plan& p, const Tiles& tiles,
                                          const std::vector<Ring>& rings, double blend);

struct Figures {
  std::map<int, LevelFigures> at_vertices;
  std::map<int, SampleFigures> at_samples;
};
Figures figures(const Plan& p, const fs::path& root, const std::vector<Ring>& rings, double blend) {
  const auto tiles = read_tiles(p, root);
  std::map<int, LevelFigures> f;
  for (const auto& [k, w] : tiles) f[k.level].tris += w->mesh.tri.size() / 3;
  const int leaf = p.info.grid.leaf_level;
  for (const auto& [k, w] : tiles) {
    if (k.level != leaf) continue;
    for (size_t v = 0; v < w->mesh.size(); ++v) {
      TileKey a = k;
      while (a.level > p.info.root_level) {
        a = a.parent();
        auto c = tiles.find(a);
        if (c == tiles.end()) continue;
        if (auto z = c->second->surface->height(w->mesh.x[v], w->mesh.y[v])) {
          const double d = std::fabs(*z - w->mesh.z[v]);
          LevelFigures& l = f[a.level];
          l.worst = std::max(l.worst, d), l.sq += d * d, ++l.n;
        }
      }
    }
  }
  return {f, grid_figures(p, tiles, rings, blend)};
}

// The next coarser lattice of `fine`, by the 3x3 binomial filter synth builds its levels with
// (downsample, runtime/kernels/height_grid.h), but NaN wherever any of the nine fine nodes is
// missing: a partial kernel at the edge of the measured area is not the level's sample.
HeightGrid strict_downsample(const HeightGrid& fine) {
  HeightGrid c = fine;
  c.spacing = 2 * fine.spacing;
  c.i0 = (fine.i0 + 1) / 2, c.j0 = (fine.j0 + 1) / 2;  // (lattice indices are >= 0 here)
  c.width = int(std::max<int64_t>(0, (fine.i0 + fine.width - 1) / 2 - c.i0 + 1));
  c.height = int(std::max<int64_t>(0, (fine.j0 + fine.height - 1) / 2 - c.j0 + 1));
  c.z.assign(size_t(c.width) * size_t(c.height), NAN);
  static const double k[3] = {0.25, 0.5, 0.25};
  for (int64_t J = c.j0; J < c.j0 + c.height; ++J)
    for (int64_t I = c.i0; I < c.i0 + c.width; ++I) {
      double sum = 0;
      bool all = true;
      for (int b = -1; b <= 1 && all; ++b)
        for (int a = -1; a <= 1 && all; ++a) {
          all = fine.contains(2 * I + a, 2 * J + b) && !std::isnan(fine.at(2 * I + a, 2 * J + b));
          if (all) sum += k[a + 1] * k[b + 1] * fine.at(2 * I + a, 2 * J + b);
        }
      if (all) c.at(I, J) = float(sum);
    }
  return c;
}

// The measure a level's bound speaks of: synth samples the finest surface, filters it level by
// level and triangulates each level within tin_error x spacing of its own samples. So each
// level is compared with the finest surface under the rewritten leaves filtered the same way,
// at the level's own sample points (the finest-vertex measure above also counts, near a wall,
// the detail no level of that spacing was ever meant to hold). `away`: only the samples farther
// than one sample spacing plus the blend from every footprint edge, where no step narrower than
// the level's samples lies (at such a step the level follows the edit, flat from half a sample
// inside, and the filtered surface is a blur of the step).
std::map<int, SampleFigures> grid_figures(const Plan& p, const Tiles& tiles,
                                          const std::vector<Ring>& rings, double blend) {
  const TileGrid& g = p.info.grid;
  const int leaf = g.leaf_level;
  auto lattice = [&](double w, double o, double sp) { return int64_t(std::llround((w - o) / sp)); };
  HeightGrid fine;
  fine.origin_x = g.origin_x, fine.origin_y = g.origin_y;
  fine.spacing = p.info.sample_spacing(leaf);
  int64_t i0 = INT64_MAX, j0 = INT64_MAX, i1 = 0, j1 = 0;
  for (const auto& [k, w] : tiles)
    if (k.level == leaf) {
      i0 = std::min(i0, lattice(g.min_x(k), g.origin_x, fine.spacing));
      j0 = std::min(j0, lattice(g.min_y(k), g.origin_y, fine.spacing));
      i1 = std::max(i1, lattice(g.max_x(k), g.origin_x, fine.spacing));
      j1 = std::max(j1, lattice(g.max_y(k), g.origin_y, fine.spacing));
    }
  std::map<int, SampleFigures> f;
  if (i0 > i1 || i0 < 0 || j0 < 0) return f;
  fine.i0 = i0, fine.j0 = j0, fine.width = int(i1 - i0 + 1), fine.height = int(j1 - j0 + 1);
  fine.z.assign(size_t(fine.width) * size_t(fine.height), NAN);
  // The lattice points of each tile of `level` (closed: border points in both tiles; `open`:
  // the east and north border left to the tile there, so each point counts once).
  auto each_point = [&](int level, double sp, bool open, auto visit) {
    for (const auto& [k, w] : tiles) {
      if (k.level != level) continue;
      const int64_t ia = lattice(g.min_x(k), g.origin_x, sp),
                    ib = lattice(g.max_x(k), g.origin_x, sp);
      const int64_t ja = lattice(g.min_y(k), g.origin_y, sp),
                    jb = lattice(g.max_y(k), g.origin_y, sp);
      for (int64_t J = ja; J < jb + (open ? 0 : 1); ++J)
        for (int64_t I = ia; I < ib + (open ? 0 : 1); ++I)
          visit(I, J, g.origin_x + double(I) * sp, g.origin_y + double(J) * sp, *w);
    }
  };
  each_point(leaf, fine.spacing, false,
             [&](int64_t I, int64_t J, double x, double y, const WorldTin& w) {
               if (std::isnan(fine.at(I, J)))
                 if (auto z = w.surface->height(x, y)) fine.at(I, J) = float(*z);
             });
  HeightGrid cur = std::move(fine);
  for (int L = leaf - 1; L >= p.info.root_level; --L) {
    cur = strict_downsample(cur);
    // The samples within one spacing plus the blend of a footprint edge, marked by walking
    // every edge in quarter samples.
    std::vector<uint8_t> near(cur.z.size(), 0);
    const double r = cur.spacing + blend;
    for (const Ring& ring : rings)
      for (size_t e = 0; e < ring.size(); ++e) {
        const auto& a = ring[e];
        const auto& b = ring[(e + 1) % ring.size()];
        const double len = std::hypot(b[0] - a[0], b[1] - a[1]);
        const int steps = int(std::ceil(4 * len / cur.spacing)) + 1;
        for (int t = 0; t <= steps; ++t) {
          const double x = a[0] + (b[0] - a[0]) * t / steps, y = a[1] + (b[1] - a[1]) * t / steps;
          for (int64_t J = lattice(y - r, g.origin_y, cur.spacing) - 1;
               J <= lattice(y + r, g.origin_y, cur.spacing) + 1; ++J)
            for (int64_t I = lattice(x - r, g.origin_x, cur.spacing) - 1;
                 I <= lattice(x + r, g.origin_x, cur.spacing) + 1; ++I)
              if (cur.contains(I, J) && std::hypot(cur.x(I) - x, cur.y(J) - y) <= r)
                near[size_t(J - cur.j0) * size_t(cur.width) + size_t(I - cur.i0)] = 1;
        }
      }
    each_point(L, cur.spacing, true,
               [&](int64_t I, int64_t J, double x, double y, const WorldTin& w) {
                 if (!cur.contains(I, J) || std::isnan(cur.at(I, J))) return;
                 const auto z = w.surface->height(x, y);
                 if (!z) return;
                 const double ref = double(cur.at(I, J)), d = std::fabs(*z - ref);
                 SampleFigures& s = f[L];
                 s.all.add(d, {x, y, *z, ref});
                 if (!near[size_t(J - cur.j0) * size_t(cur.width) + size_t(I - cur.i0)])
                   s.away.add(d, {x, y, *z, ref});
               });
  }
  return f;
}

// A bare osgDB read + write of the files the plan rewrites: the floor a build cannot beat.
double bare_io(const Plan& p, const fs::path& src, const fs::path& dir) {
  fs::create_directories(dir);
  const auto t0 = Clock::now();
  for (size_t i = 0; i < p.files.size(); ++i) {
    auto n = read_node(src / p.files[i].path);
    if (n.ok()) (void)write_node(**n, dir / (std::to_string(i) + "." + p.info.format));
  }
  return since(t0);
}

}  // namespace

int main(int argc, char** argv) {
  const int jobs = argc > 1 ? std::atoi(argv[1]) : 1;
  std::vector<size_t> ns;
  for (int i = 2; i < argc; ++i) ns.push_back(size_t(std::atol(argv[i])));
  if (ns.empty()) ns = {10, 100, 1000};
  const fs::path dir = fs::temp_directory_path() / "r3dm-city-bench";
  fs::remove_all(dir);
  fs::create_directories(dir);
  SynthOptions so;
  so.out = dir / "src";
  so.jobs = 2;
  so.buildings = 1000;
  auto s = synth(so);
  if (!s.ok()) return std::fprintf(stderr, "synth: %s\n", s.status().message().c_str()), 1;
  std::printf("city_bench: procedural 1 km demo + %zu building blobs (%s), build -j%d\n",
              s->building_footprints.size(), s->buildings_geojson.string().c_str(), jobs);
  auto source_report = inspect(so.out, false);
  if (!source_report.ok()) return 1;
  std::map<int, InspectLevel> source_levels = source_report->levels;
  std::printf(
      "columns: triangles of the whole level (all) and of the rewritten tiles; deviation "
      "(m) of each level from the finest surface at the finest vertices under the "
      "rewritten tiles (max, rms); the level's TIN bound tin_error x spacing\n");
  for (size_t n : ns) {
    auto p = plan_of(dir / ("city" + std::to_string(n) + ".toml"),
                     manifest(s->building_footprints, n), so.out);
    if (!p) return 1;
    BuildOptions bo;
    bo.out = dir / ("out" + std::to_string(n));
    bo.jobs = jobs;
    auto t0 = Clock::now();
    auto r = build(*p, bo);
    const double tb = since(t0);
    if (!r.ok()) return std::fprintf(stderr, "build: %s\n", r.status().message().c_str()), 1;
    const double tio = bare_io(*p, so.out, dir / ("bare" + std::to_string(n)));
    std::printf(
        "\nN = %zu: %zu files rewritten; build %.3f s, bare osgDB read+write %.3f s, "
        "ratio %.1fx; %.2f ms per edit\n",
        n, r->files_rewritten, tb, tio, tb / tio, 1e3 * tb / double(n));
    const std::vector<Ring> rings(
        s->building_footprints.begin(),
        s->building_footprints.begin() + long(std::min(n, s->building_footprints.size())));
    const double blend = std::atof(blend_text().c_str());
    const auto src = figures(*p, so.out, rings, blend), out = figures(*p, bo.out, rings, blend);
    auto checked = inspect(bo.out, true);
    if (!checked.ok())
      return std::fprintf(stderr, "inspect: %s\n", checked.status().message().c_str()), 1;
    std::printf("  inspect --check: %zu problems%s%s\n", checked->problems.size(),
                checked->problems.empty() ? "" : "; first: ",
                checked->problems.empty() ? "" : checked->problems[0].message.c_str());
    std::printf("  %5s %9s %9s %6s %9s %9s %6s %8s %8s %8s %8s %7s\n", "level", "all src",
                "all edit", "ratio", "src tris", "edit tris", "ratio", "src max", "edit max",
                "src rms", "edit rms", "bound");
    for (const auto& [L, e] : out.at_vertices) {
      const LevelFigures& o = src.at_vertices.count(L) ? src.at_vertices.at(L) : LevelFigures{};
      const double bound = p->info.tin_error * p->info.sample_spacing(L);
      const size_t all_s = source_levels[L].triangles, all_e = checked->levels[L].triangles;
      std::printf("  %5d %9zu %9zu %6.2f %9zu %9zu %6.2f %8.3f %8.3f %8.3f %8.3f %7.3f\n", L, all_s,
                  all_e, all_s ? double(all_e) / double(all_s) : 0.0, o.tris, e.tris,
                  o.tris ? double(e.tris) / double(o.tris) : 0.0, o.worst, e.worst, o.rms(),
                  e.rms(), bound);
    }
    std::printf(
        "  at the level's own samples, against the finest surface filtered as synth builds the "
        "level; 'away': farther than a sample + the blend from every footprint edge:\n"
        "  %5s %8s %8s %8s %8s %9s %9s %7s  %s\n",
        "level", "src max", "edit max", "src rms", "edit rms", "away src", "away edit", "bound",
        "edit's worst (x, y: level vs filtered finest), all and away");
    for (const auto& [L, e] : out.at_samples) {
      const SampleFigures& o = src.at_samples.count(L) ? src.at_samples.at(L) : SampleFigures{};
      std::printf(
          "  %5d %8.3f %8.3f %8.3f %8.3f %9.3f %9.3f %7.3f  %.1f, %.1f: %.2f vs %.2f; %.1f, %.1f: "
          "%.2f vs %.2f\n",
          L, o.all.worst, e.all.worst, o.all.rms(), e.all.rms(), o.away.worst, e.away.worst,
          p->info.tin_error * p->info.sample_spacing(L), e.all.at[0], e.all.at[1], e.all.at[2],
          e.all.at[3], e.away.at[0], e.away.at[1], e.away.at[2], e.away.at[3]);
    }
    std::fflush(stdout);
  }
  if (!std::getenv("R3DM_BENCH_KEEP")) fs::remove_all(dir);  // kept: to profile a build by hand
  return 0;
}
