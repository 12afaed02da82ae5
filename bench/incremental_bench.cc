// Incremental rebuilds: one edit of a 100- and a 1000-edit manifest changed (its blend), built
// into the OUT of the previous build, against a clean build of the same manifest and a clean
// build of that edit alone, all in one run on the procedural 1 km demo dataset.
//
//   build/bench/incremental_bench [JOBS]
// Targets (issue 15): incremental <= 0.3x the clean build; <= 1.5x a clean build of the edit alone.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "compiler/resolve.h"
#include "compiler/validate.h"
#include "runtime/executor.h"
#include "runtime/synth/synth.h"

using namespace r3dm;
namespace fs = std::filesystem;

namespace {

std::string manifest(size_t n, double blend_of_first) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> x(536600, 537550), y(6474780, 6475730), s(4, 25);
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(2);
  o << "schema_version = 1\ncrs = \"EPSG:3006+5613\"\n";
  for (size_t i = 0; i < n; ++i) {
    const double x0 = x(rng), y0 = y(rng), w = s(rng);
    o << "\n[[edit]]\nid = \"e" << i
      << "\"\nkind = \"flatten\"\nheight = \"min\"\nblend = " << (i == 0 ? blend_of_first : 2.0)
      << "\n\n[edit.footprint]\npolygon = [[" << x0 << ", " << y0 << "], [" << x0 + w << ", " << y0
      << "], [" << x0 + w << ", " << y0 + w * 0.8 << "], [" << x0 << ", " << y0 + w << "]]\n";
  }
  return o.str();
}

std::optional<Plan> plan_of(const fs::path& file, const std::string& text,
                            const fs::path& dataset) {
  std::ofstream(file) << text;
  Diagnostics d;
  Manifest m;
  std::optional<Plan> p;
  if (load_manifest(file.string(), ValidateOptions{}, d, m)) p = resolve(m, dataset.string(), d);
  if (!p) std::fputs(d.render().c_str(), stderr);
  return p;
}

double timed_build(const Plan& p, const fs::path& out, int jobs, bool clean,
                   size_t* rebuilt = nullptr) {
  BuildOptions o;
  o.out = out;
  o.jobs = jobs;
  o.clean = clean;
  const auto t0 = std::chrono::steady_clock::now();
  auto r = build(p, o);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!r.ok()) std::fprintf(stderr, "build: %s\n", r.status().message().c_str());
  if (rebuilt && r.ok()) *rebuilt = r->files_rewritten;
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  const int jobs = argc > 1 ? std::atoi(argv[1]) : 2;
  const fs::path dir = fs::temp_directory_path() / "r3dm-incremental-bench";
  fs::remove_all(dir);
  fs::create_directories(dir);
  SynthOptions so;
  so.out = dir / "src";
  so.jobs = jobs;
  if (auto s = synth(so); !s.ok())
    return std::fprintf(stderr, "synth: %s\n", s.status().message().c_str()), 1;
  std::printf("%6s %10s %12s %10s %12s %8s %10s\n", "edits", "clean s", "incremental s", "alone s",
              "inc/clean", "inc/alone", "rebuilt");
  for (size_t n : {size_t(100), size_t(1000)}) {
    auto before = plan_of(dir / "a.toml", manifest(n, 2.0), so.out),
         after = plan_of(dir / "b.toml", manifest(n, 5.0), so.out);
    auto alone = plan_of(dir / "c.toml", manifest(1, 5.0), so.out);
    if (!before || !after || !alone) return std::fprintf(stderr, "manifest does not plan\n"), 1;
    const fs::path out = dir / ("out" + std::to_string(n));
    timed_build(*before, out, jobs, true);
    size_t rebuilt = 0;
    const double inc = timed_build(*after, out, jobs, false, &rebuilt);
    const double clean = timed_build(*after, dir / ("clean" + std::to_string(n)), jobs, true);
    const double one = timed_build(*alone, dir / ("alone" + std::to_string(n)), jobs, true);
    std::printf("%6zu %10.2f %12.2f %10.2f %12.3f %8.2f %7zu/%zu\n", n, clean, inc, one,
                inc / clean, inc / one, rebuilt, after->files.size());
  }
  fs::remove_all(dir);
  return 0;
}
