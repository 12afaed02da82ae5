#pragma once
// The one worker pool of the build and of synth: jobs numbered 0..n-1 taken in turn by up to
// `jobs` threads (the calling thread is one of them). Callers write each job's result into its
// own slot and merge in index order, so the output does not depend on the thread count.
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <thread>
#include <vector>

namespace r3dm {

// Calls f(i) once for every i < n, on min(jobs, n) threads (at least the calling one); returns
// when all calls have. f must be safe to call concurrently for different i.
template <class F>
void parallel_for(size_t n, int jobs, F f) {
  std::atomic<size_t> next{0};
  auto worker = [&] {
    for (size_t i; (i = next.fetch_add(1)) < n;) f(i);
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < std::min<int>(jobs, int(n)); ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
}

}  // namespace r3dm
