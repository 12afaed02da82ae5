#pragma once
// What several benchmarks share: a wall clock, and a manifest text written and planned the way
// `r3dm-edit plan` does it (diagnostics to stderr when it fails).
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include "compiler/resolve.h"
#include "compiler/validate.h"

namespace r3dm::bench {

using Clock = std::chrono::steady_clock;

// Seconds since t0.
inline double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Writes `text` to `file` and plans it against `dataset`.
inline std::optional<Plan> plan_of(const std::filesystem::path& file, const std::string& text,
                                   const std::filesystem::path& dataset) {
  std::ofstream(file) << text;
  Diagnostics d;
  auto p = plan_manifest_file(file.string(), dataset.string(), d);
  if (!p) std::fputs(d.render().c_str(), stderr);
  return p;
}

}  // namespace r3dm::bench
