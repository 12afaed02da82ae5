// Plan cost does not grow with the dataset: the same manifest planned against the small
// procedural dataset and against a country-sized index of it (dataset.xml with roots covering
// about 800 km x 1600 km, i.e. ~3e8 leaf tiles, plus only the descriptors the edits touch).
//
//   build/bench/plan_scale_bench [REPEATS]
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "bench/bench_util.h"
#include "compiler/resolve.h"
#include "compiler/validate.h"
#include "runtime/dataset.h"
#include "runtime/synth/synth.h"

using namespace r3dm;
namespace fs = std::filesystem;

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::atoi(argv[1]) : 20;
  const fs::path dir = fs::temp_directory_path() / "r3dm-plan-bench";
  fs::remove_all(dir);
  fs::create_directories(dir);
  SynthOptions o;
  o.out = dir / "small";
  o.extent = std::array<double, 4>{536832, 6475008, 537088, 6475264};
  o.levels = 3;
  o.texture_size = 32;
  if (auto s = synth(o); !s.ok()) {
    std::fprintf(stderr, "synth: %s\n", s.status().message().c_str());
    return 1;
  }
  // The country: same grid, root level 5 (65.5 km tiles) over SWEREF 99 TM's Sweden.
  auto small = Dataset::open(o.out);
  const DatasetInfo country = bench::country_index(small->info);
  const fs::path big = dir / "country";
  fs::copy(o.out, big, fs::copy_options::recursive);
  write_dataset_info(big / "dataset.xml", country);
  // Descriptors of the ancestors of the small dataset's root (levels 5..11), each listing the
  // next one down as its child: what an index holds, and what the plan walks to reach the tiles.
  const TileKey root = small->info.roots[0];
  for (int L = 5; L < root.level; ++L) {
    const TileKey a = root.ancestor(L);
    const fs::path file = big / country.descriptor_path(a);
    fs::create_directories(file.parent_path());
    bench::write_fixture_descriptor(file, country, a, {root.ancestor(L + 1)});
  }
  size_t leaf_tiles = country.roots.size() << (2 * (country.grid.leaf_level - 5));
  const fs::path m = dir / "m.toml";
  std::ofstream(m) << "schema_version = 1\ncrs = \"EPSG:3006+5613\"\n\n[[edit]]\nid = \"a\"\nkind "
                      "= \"flatten\"\nheight = \"median\"\n"
                      "blend = 10.0\n\n[edit.footprint]\npolygon = [[536850.0, 6475020.0], "
                      "[536950.0, 6475020.0], [536950.0, 6475120.0], [536850.0, 6475120.0]]\n";
  Diagnostics d;
  Manifest man;
  if (!load_manifest(m.string(), {}, d, man)) {
    std::fputs(d.render().c_str(), stderr);
    return 1;
  }
  auto time_plan = [&](const fs::path& ds, size_t& tiles) {
    double best = 1e9;
    for (int i = 0; i < repeats; ++i) {
      Diagnostics dd;
      const auto t0 = std::chrono::steady_clock::now();
      auto p = resolve(man, ds.string(), dd);
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (!p) {
        std::fputs(dd.render().c_str(), stderr);
        std::exit(1);
      }
      tiles = 0;
      for (const auto& f : p->files) tiles += f.tiles.size();
      best = std::min(best, s);
    }
    return best;
  };
  size_t t_small = 0, t_big = 0;
  const double a = time_plan(o.out, t_small), b = time_plan(big, t_big);
  std::printf("plan, best of %d runs:\n", repeats);
  std::printf("  small dataset   %8zu leaf tiles   %6.2f ms   %zu tiles planned\n", size_t(16),
              a * 1e3, t_small);
  std::printf("  country index   %8.2e leaf tiles %6.2f ms   %zu tiles planned\n",
              double(leaf_tiles), b * 1e3, t_big);
  std::printf("  ratio country / small: %.2f (the dataset is %.1e times larger)\n", b / a,
              double(leaf_tiles) / 16.0);
  fs::remove_all(dir);
  return 0;
}
