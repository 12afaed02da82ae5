#pragma once
// inspect: describes a dataset and, with check, verifies its structure the way the thesis's
// repair step (3.5) needed: links, names, one Geode per transform, descriptors, no cracks.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "runtime/dataset.h"
#include "runtime/progress.h"
#include "runtime/result.h"

namespace r3dm {

struct InspectLevel {
  size_t tiles = 0, files = 0, vertices = 0, triangles = 0, geometries = 0;
};

struct Problem {
  std::string file;  // relative to the dataset root
  std::string node;  // transform or node name, "" for the file itself
  std::string message;
};

struct InspectReport {
  DatasetInfo info;
  std::map<int, InspectLevel> levels;
  uint64_t bytes = 0;
  std::vector<Problem> problems;  // filled only when checking
};

// Walks the quadtree from the roots, reading every descriptor and tile file once.
// With `check`, records every structural problem; otherwise stops at the first unreadable file.
Result<InspectReport> inspect(const std::filesystem::path& dataset, bool check,
                              const ProgressFn& progress = {});

// Human-readable summary (and problems), and a stable JSON form (docs/dataset-format.md).
std::string format_report(const InspectReport& r, const std::filesystem::path& dataset);
std::string report_json(const InspectReport& r);

}  // namespace r3dm
