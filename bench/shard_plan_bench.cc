// Sharded builds on paper: a manifest of 100 000 edits over a country-sized index (dataset.xml
// with root tiles of level 5 over about 800 km x 1600 km, ~3e8 leaf tiles, plus only the
// descriptors the edits touch, as plan_scale_bench does), planned, then split into shares.
// Prints plan time, the share balance (max / mean files per shard, and a lower bound on what any
// split into whole root subtrees can do) for several N, the time of the assignment, and peak
// memory (getrusage). Measured figures: bench/shard_plan_results.md.
//
//   build/bench/shard_plan_bench [EDITS] [TOWNS]
// Two manifests of EDITS (default 100 000) small offsets: "towns", TOWNS (default 100) places of
// equal size spread over the country; "zipf", the same places sized 1/rank (one city holds a fifth
// of the edits), the harder case for whole-subtree shares.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>

#include "bench/bench_util.h"
#include "compiler/resolve.h"
#include "compiler/validate.h"
#include "runtime/dataset.h"
#include "runtime/exec/shards.h"
#include "runtime/synth/synth.h"

using namespace r3dm;
namespace fs = std::filesystem;

namespace {

using bench::Clock;
using bench::since;
double peak_mib() {
  struct rusage u {};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) / 1024.0;
}

struct Edit {
  double x, y;  // south-west corner of an 8 m square well inside one leaf tile
};

// `count` edits around `towns` centres (discs of 1.5 km); town i holds a share ~ 1/(i+1) if zipf.
std::vector<Edit> make_edits(const DatasetInfo& info, size_t count, int towns, bool zipf) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> cx(info.extent.min[0] + 5e3, info.extent.max[0] - 5e3),
      cy(info.extent.min[1] + 5e3, info.extent.max[1] - 5e3), unit(0, 1);
  std::vector<std::array<double, 2>> centre(static_cast<size_t>(towns));
  std::vector<double> weight(static_cast<size_t>(towns));
  double total = 0;
  for (int i = 0; i < towns; ++i)
    centre[size_t(i)] = {cx(rng), cy(rng)}, total += weight[size_t(i)] = zipf ? 1.0 / (i + 1) : 1.0;
  const TileGrid& g = info.grid;
  std::vector<Edit> out;
  for (int i = 0; i < towns; ++i) {
    const size_t n = size_t(double(count) * weight[size_t(i)] / total + 0.5);
    for (size_t e = 0; e < n && out.size() < count; ++e) {
      const double r = 1500 * std::sqrt(unit(rng)), a = 2 * M_PI * unit(rng);
      const TileKey k = g.key_at(g.leaf_level, centre[size_t(i)][0] + r * std::cos(a),
                                 centre[size_t(i)][1] + r * std::sin(a));
      out.push_back({g.min_x(k) + 8 + 40 * unit(rng), g.min_y(k) + 8 + 40 * unit(rng)});
    }
  }
  return out;
}

std::string manifest_text(const std::vector<Edit>& edits) {
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(2);
  o << "schema_version = 1\ncrs = \"EPSG:3006+5613\"\n";
  for (size_t i = 0; i < edits.size(); ++i) {
    const double x = edits[i].x, y = edits[i].y;
    o << "\n[[edit]]\nid = \"e" << i << "\"\nkind = \"offset\"\ndz = 0.5\n\n[edit.footprint]\n"
      << "polygon = [[" << x << ", " << y << "], [" << x + 8 << ", " << y << "], [" << x + 8 << ", "
      << y + 8 << "], [" << x << ", " << y + 8 << "]]\n";
  }
  return o.str();
}

// Descriptors of every file from the root down to each edit's leaf; each lists the children the
// edits reach (a finest file: all four leaves).
size_t write_descriptors(const fs::path& dir, const DatasetInfo& info,
                         const std::vector<Edit>& edits) {
  const TileGrid& g = info.grid;
  std::map<TileKey, std::set<TileKey>> children;
  for (const Edit& e : edits) {
    const TileKey leaf = g.key_at(g.leaf_level, e.x, e.y);
    for (TileKey k = leaf.parent(); k.level >= info.root_level; k = k.parent()) {
      auto& c = children[k];
      if (k.level + 1 == g.leaf_level)
        for (int i = 0; i < 4; ++i) c.insert(k.child(i));
      else
        c.insert(leaf.ancestor(k.level + 1));
      if (k.level == info.root_level) break;
    }
  }
  for (const auto& [k, c] : children) {
    const fs::path p = dir / info.descriptor_path(k);
    fs::create_directories(p.parent_path());
    bench::write_fixture_descriptor(p, info, k, std::vector<TileKey>(c.begin(), c.end()));
  }
  return children.size();
}

void report(const char* name, const Plan& plan, double load_s, double plan_s) {
  std::map<TileKey, size_t> subtree;
  for (const PlanFile& f : plan.files) ++subtree[f.key.ancestor(plan.info.root_level)];
  std::vector<size_t> sizes;  // files per root subtree, largest first
  for (const auto& [k, n] : subtree) sizes.push_back(n);
  std::sort(sizes.rbegin(), sizes.rend());
  const size_t largest = sizes.empty() ? 0 : sizes[0];
  std::printf(
      "%s: %zu edits, %zu files in %zu root subtrees (largest %zu); manifest %.2f s, "
      "plan %.2f s\n",
      name, plan.edits.size(), plan.files.size(), subtree.size(), largest, load_s, plan_s);
  std::printf("  %6s %10s %12s %14s\n", "shards", "max/mean", "best split", "assign s");
  for (int n : {2, 4, 8, 16, 32, 64}) {
    const auto t = Clock::now();
    const auto share = exec::assign_shards(plan, n);
    const double s = since(t);
    std::vector<size_t> load(size_t(n), 0);
    for (const auto& [path, i] : share) ++load[size_t(i)];
    const double mean = double(plan.files.size()) / n;
    const double most = double(*std::max_element(load.begin(), load.end()));
    // No split into whole subtrees does better than the largest subtree, the mean, or the two
    // subtrees that must share a shard among the N + 1 largest.
    double best = std::max(double(largest), mean);
    if (sizes.size() > size_t(n))
      best = std::max(best, double(sizes[size_t(n) - 1] + sizes[size_t(n)]));
    std::printf("  %6d %10.3f %12.3f %14.4f\n", n, most / mean, best / mean, s);
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // progress while it runs, also into a file
  const size_t count = argc > 1 ? size_t(std::atol(argv[1])) : 100000;
  const int towns = argc > 2 ? std::atoi(argv[2]) : 100;
  const fs::path dir = fs::temp_directory_path() / "r3dm-shard-plan-bench";
  fs::remove_all(dir);
  fs::create_directories(dir);
  SynthOptions o;  // only for a DatasetInfo of the demo grid and CRS
  o.out = dir / "small";
  o.extent = std::array<double, 4>{536832, 6475008, 537088, 6475264};
  o.levels = 2;
  o.texture_size = 32;
  if (auto s = synth(o); !s.ok())
    return std::fprintf(stderr, "synth: %s\n", s.status().message().c_str()), 1;
  const DatasetInfo country = bench::country_index(Dataset::open(o.out)->info);
  std::printf("country index: %zu roots, %.2e leaf tiles\n", country.roots.size(),
              double(country.roots.size() << (2 * (country.grid.leaf_level - 5))));
  for (bool zipf : {false, true}) {
    const fs::path big = dir / (zipf ? "zipf" : "towns");
    fs::create_directories(big);
    write_dataset_info(big / "dataset.xml", country);
    const auto edits = make_edits(country, count, towns, zipf);
    auto t = Clock::now();
    const size_t written = write_descriptors(big, country, edits);
    std::printf("fixture: %zu descriptors written in %.1f s\n", written, since(t));
    const fs::path m = dir / (zipf ? "zipf.toml" : "towns.toml");
    std::ofstream(m) << manifest_text(edits);
    t = Clock::now();
    Diagnostics d;
    Manifest man;
    if (!load_manifest(m.string(), {}, d, man)) return std::fputs(d.render().c_str(), stderr), 1;
    const double load_s = since(t);
    t = Clock::now();
    auto plan = resolve(man, big.string(), d);
    if (!plan) return std::fputs(d.render().c_str(), stderr), 1;
    report(zipf ? "zipf" : "towns", *plan, load_s, since(t));
    std::printf("  peak memory so far: %.0f MiB\n", peak_mib());
  }
  fs::remove_all(dir);
  return 0;
}
