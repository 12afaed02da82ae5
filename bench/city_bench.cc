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

std::string manifest(const std::vector<Ring>& rings, size_t n) {
  std::ostringstream o;
  o << "schema_version = 1\ncrs = \"EPSG:3006+5613\"\n";
  for (size_t i = 0; i < n && i < rings.size(); ++i) {
    o << "\n[[edit]]\nid = \"b" << i << "\"\nkind = \"flatten\"\nheight = \"min\"\nblend = "
      << (std::getenv("R3DM_CITY_BLEND") ? std::getenv("R3DM_CITY_BLEND") : "2.0")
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
std::map<TileKey, std::unique_ptr<WorldTin>> read_tiles(const Plan& p, const fs::path& root) {
  std::map<TileKey, std::unique_ptr<WorldTin>> out;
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
  double rms() const { return n ? std::sqrt(sq / double(n)) : 0.0; }
};

// Per level: triangles of the rewritten tiles, and the worst |level surface - finest surface|
// at the finest vertices (the finest level's own figure is 0 by definition).
std::map<int, LevelFigures> figures(const Plan& p, const fs::path& root) {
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
    const auto src = figures(*p, so.out), out = figures(*p, bo.out);
    auto checked = inspect(bo.out, true);
    if (!checked.ok())
      return std::fprintf(stderr, "inspect: %s\n", checked.status().message().c_str()), 1;
    std::printf("  inspect --check: %zu problems%s%s\n", checked->problems.size(),
                checked->problems.empty() ? "" : "; first: ",
                checked->problems.empty() ? "" : checked->problems[0].message.c_str());
    std::printf("  %5s %9s %9s %6s %9s %9s %6s %8s %8s %8s %8s %7s\n", "level", "all src",
                "all edit", "ratio", "src tris", "edit tris", "ratio", "src max", "edit max",
                "src rms", "edit rms", "bound");
    for (const auto& [L, e] : out) {
      const LevelFigures& o = src.count(L) ? src.at(L) : LevelFigures{};
      const double bound = p->info.tin_error * p->info.grid.tile_size(L) / p->info.grid_cells;
      const size_t all_s = source_levels[L].triangles, all_e = checked->levels[L].triangles;
      std::printf("  %5d %9zu %9zu %6.2f %9zu %9zu %6.2f %8.3f %8.3f %8.3f %8.3f %7.3f\n", L, all_s,
                  all_e, all_s ? double(all_e) / double(all_s) : 0.0, o.tris, e.tris,
                  o.tris ? double(e.tris) / double(o.tris) : 0.0, o.worst, e.worst, o.rms(),
                  e.rms(), bound);
    }
    std::fflush(stdout);
  }
  if (!std::getenv("R3DM_BENCH_KEEP")) fs::remove_all(dir);  // kept: to profile a build by hand
  return 0;
}
