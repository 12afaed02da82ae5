// Incremental rebuilds: one edit of a 100- and a 1000-edit manifest changed (its blend), built
// into the OUT of the previous build, against a clean build of the same manifest and a clean
// build of that edit alone, all in one run on the procedural 1 km demo dataset.
//
//   build/bench/incremental_bench [JOBS] [REPEATS]
// Targets (issue 15): incremental <= 0.3x the clean build; <= 1.5x a clean build of the edit alone.
// Each time is the best of REPEATS (default 3): on a shared machine single runs vary by 2x.
// Measured figures: bench/incremental_results.md.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "bench/bench_util.h"
#include "runtime/executor.h"
#include "runtime/synth/synth.h"

using namespace r3dm;
namespace fs = std::filesystem;
using bench::plan_of;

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

struct Times {
  double wall = 1e9, cpu = 1e9;  // seconds: the best of the runs so far
};

double cpu_seconds() {
  struct rusage u {};
  getrusage(RUSAGE_SELF, &u);  // all threads of the process: the build's workers too
  return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

void timed_build(const Plan& p, const fs::path& out, int jobs, bool clean, Times& best,
                 size_t* rebuilt = nullptr) {
  BuildOptions o;
  o.out = out;
  o.jobs = jobs;
  o.clean = clean;
  const double c0 = cpu_seconds();
  const auto t0 = std::chrono::steady_clock::now();
  auto r = build(p, o);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  best.wall = std::min(best.wall, s), best.cpu = std::min(best.cpu, cpu_seconds() - c0);
  if (!r.ok()) std::fprintf(stderr, "build: %s\n", r.status().message().c_str());
  if (rebuilt && r.ok()) *rebuilt = r->files_rewritten;
}

}  // namespace

int main(int argc, char** argv) {
  const int jobs = argc > 1 ? std::atoi(argv[1]) : 2;
  const int repeats = argc > 2 ? std::max(1, std::atoi(argv[2])) : 3;
  const fs::path dir = fs::temp_directory_path() / "r3dm-incremental-bench";
  fs::remove_all(dir);
  fs::create_directories(dir);
  SynthOptions so;
  so.out = dir / "src";
  so.jobs = jobs;
  if (auto s = synth(so); !s.ok())
    return std::fprintf(stderr, "synth: %s\n", s.status().message().c_str()), 1;
  std::printf("best of %d runs; wall seconds (CPU seconds of the process, all threads)\n", repeats);
  std::printf("%6s %14s %14s %14s %14s %14s %8s\n", "edits", "clean", "incremental", "alone",
              "inc/clean", "inc/alone", "rebuilt");
  for (size_t n : {size_t(100), size_t(1000)}) {
    auto before = plan_of(dir / "a.toml", manifest(n, 2.0), so.out),
         after = plan_of(dir / "b.toml", manifest(n, 5.0), so.out);
    auto alone = plan_of(dir / "c.toml", manifest(1, 5.0), so.out);
    if (!before || !after || !alone) return std::fprintf(stderr, "manifest does not plan\n"), 1;
    const fs::path out = dir / ("out" + std::to_string(n));
    size_t rebuilt = 0;
    Times inc, clean, one, ignored;
    for (int r = 0; r < repeats; ++r) {
      // Fresh folders each time: the incremental build follows a build of the old manifest,
      // the clean builds replace nothing.
      const std::string tag = std::to_string(n) + "-" + std::to_string(r);
      timed_build(*before, out, jobs, true, ignored);
      timed_build(*after, out, jobs, false, inc, &rebuilt);
      timed_build(*after, dir / ("clean" + tag), jobs, true, clean);
      timed_build(*alone, dir / ("alone" + tag), jobs, true, one);
    }
    std::printf("%6zu %6.3f (%.3f) %6.3f (%.3f) %6.3f (%.3f) %6.3f (%.3f) %6.2f (%.2f) %4zu/%zu\n",
                n, clean.wall, clean.cpu, inc.wall, inc.cpu, one.wall, one.cpu,
                inc.wall / clean.wall, inc.cpu / clean.cpu, inc.wall / one.wall, inc.cpu / one.cpu,
                rebuilt, after->files.size());
  }
  fs::remove_all(dir);
  return 0;
}
