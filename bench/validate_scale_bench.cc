// validate --dataset grows with the edits only: N small offset edits (default 1000 and 3000)
// checked against the small procedural dataset, timed for validation alone and for the
// coverage check (check_coverage), next to the per-edit cost.
//
//   build/bench/validate_scale_bench [EDITS...]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <vector>

#include "compiler/coverage.h"
#include "compiler/validate.h"
#include "runtime/dataset.h"
#include "runtime/synth/synth.h"

using namespace r3dm;
namespace fs = std::filesystem;

int main(int argc, char** argv) {
  std::vector<size_t> counts;
  for (int i = 1; i < argc; ++i) counts.push_back(size_t(std::atoll(argv[i])));
  if (counts.empty()) counts = {1000, 3000};
  const fs::path dir = fs::temp_directory_path() / "r3dm-validate-bench";
  fs::remove_all(dir);
  fs::create_directories(dir);
  SynthOptions o;
  o.out = dir / "ds";
  o.extent = std::array<double, 4>{536832, 6475008, 537088, 6475264};
  o.levels = 3;
  o.texture_size = 32;
  if (auto s = synth(o); !s.ok()) {
    std::fprintf(stderr, "synth: %s\n", s.status().message().c_str());
    return 1;
  }
  auto ds = Dataset::open(o.out);
  if (!ds.ok()) return 1;
  for (size_t n : counts) {
    const fs::path m = dir / ("m" + std::to_string(n) + ".toml");
    {
      std::ofstream f(m);
      f.precision(12);
      f << "schema_version = 1\ncrs = \"EPSG:3006+5613\"\n";
      for (size_t i = 0; i < n; ++i) {
        const double x = 536840 + double(i % 40) * 6, y = 6475010 + double(i / 40 % 80) * 3;
        f << "\n[[edit]]\nid = \"e" << i
          << "\"\nkind = \"offset\"\ndz = 1.0\n\n[edit.footprint]\npolygon = [[" << x << ", " << y
          << "], [" << x + 4 << ", " << y << "], [" << x + 4 << ", " << y + 2 << "], [" << x << ", "
          << y + 2 << "]]\n";
      }
    }
    auto t0 = std::chrono::steady_clock::now();
    Diagnostics d;
    Manifest man;
    const bool ok = load_manifest(m.string(), {}, d, man);
    const double load =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    t0 = std::chrono::steady_clock::now();
    check_coverage(man, ds->info, d);
    const double cover =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!ok || d.has_errors()) std::fputs(d.render().substr(0, 400).c_str(), stderr);
    std::printf("%6zu edits: validate %.3f s, coverage %.3f s (%.1f us per edit)%s\n", n, load,
                cover, 1e6 * cover / double(n), ok && !d.has_errors() ? "" : "  (errors!)");
  }
  fs::remove_all(dir);
  return 0;
}
