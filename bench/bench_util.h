#pragma once
// What several benchmarks share: a wall clock, and a manifest text written and planned the way
// `r3dm-edit plan` does it (diagnostics to stderr when it fails).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "compiler/resolve.h"
#include "compiler/validate.h"
#include "runtime/dataset.h"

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

// A country-size index on `small`'s grid: root level 5 (65.5 km tiles) over SWEREF 99 TM's
// Sweden (800 km x 1600 km), roots in key order.
inline DatasetInfo country_index(const DatasetInfo& small) {
  DatasetInfo country = small;
  country.root_level = 5;
  country.roots.clear();
  const double s5 = country.grid.tile_size(5);
  for (double y = 6100000; y < 7700000; y += s5)
    for (double x = 200000; x < 1000000; x += s5)
      country.roots.push_back(country.grid.key_at(5, x, y));
  std::sort(country.roots.begin(), country.roots.end());
  country.extent.min = {200000, 6100000, -10};
  country.extent.max = {1000000, 7700000, 2100};
  return country;
}

// A descriptor as synth writes it, with the children that exist; written plainly (no fsync:
// this is the bench's fixture, not a dataset r3dm-edit publishes).
inline void write_fixture_descriptor(const std::filesystem::path& file, const DatasetInfo& info,
                                     const TileKey& k, const std::vector<TileKey>& children) {
  const TileGrid& g = info.grid;
  auto level = [&](const TileKey& c, bool child) {
    const double h = g.tile_size(c.level) / 2;
    std::ostringstream o;
    o.setf(std::ios::fixed);
    o.precision(6);
    o << (child ? "<level>" : "") << "<name>" << c.name() << "</name><translate>" << g.min_x(c) + h
      << " " << g.min_y(c) + h << " 0</translate><rotate>0 0 0</rotate><bbox>" << -h << " " << h
      << " " << -h << " " << h << " 0 100</bbox><resolution>" << info.resolution(c.level)
      << "</resolution>";
    if (child)  // a leaf lives in its parent's file
      o << "<link>" << (c.level < g.leaf_level ? "../../" + info.file_path(c) : k.name() + ".osgb")
        << "</link>";
    o << (child ? "</level>" : "");
    return o.str();
  };
  std::ofstream f(file);
  f << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<s3d version=\"0.91\"><model link=\""
    << k.name() << ".osgb\"><meta><version>r3dm-edit 0.1.0</version><date>2000-01-01T00:00:00"
    << "</date><cs><hcs>EPSG:3006</hcs><vcs>EPSG:5613</vcs></cs></meta>" << level(k, false)
    << "<lod>";
  for (const TileKey& c : children) f << level(c, true);
  f << "</lod></model></s3d>\n";
}

}  // namespace r3dm::bench
