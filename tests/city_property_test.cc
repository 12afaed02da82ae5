// Property test of issue 13: hundreds of random edit polygons of mixed kinds (flatten, offset,
// model with clear_footprint) that overlap, nest, touch, share edges and cross tile borders and
// corners; after the build, inspect --check is clean at every level (no cracks: every border
// vertex of a tile exists in its neighbour, at the same height).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "runtime/dataset.h"
#include "runtime/executor.h"
#include "runtime/inspect.h"
#include "tests/test_util.h"

namespace r3dm {
namespace {

namespace fs = std::filesystem;
using Ring = std::vector<std::array<double, 2>>;

Ring box(double cx, double cy, double hw, double hd, double a) {
  const double c = std::cos(a), s = std::sin(a);
  Ring r;
  for (auto [u, v] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}})
    r.push_back({cx + c * u * hw - s * v * hd, cy + s * u * hw + c * v * hd});
  return r;
}

std::string polygon(const Ring& r) {
  std::string s = "[";
  for (size_t i = 0; i < r.size(); ++i)
    s += (i ? ", [" : "[") + format_fixed(r[i][0], 3) + ", " + format_fixed(r[i][1], 3) + "]";
  return s + "]";
}

// n random edits over [x0, x1] x [y0, y1] (tiles of 64 m from the origin).
std::string random_manifest(int n, double x0, double y0, double x1, double y1, uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto uni = [&](double a, double b) { return a + (b - a) * double(rng() >> 11) * 0x1.0p-53; };
  std::ostringstream o;
  o << "schema_version = 1\ncrs = \"EPSG:3006+5613\"\n";
  double px = 0, py = 0, phw = 0, phd = 0, pa = 0;
  for (int i = 0; i < n; ++i) {
    double hw = uni(1, 15), hd = uni(1, 10), a = uni(0, M_PI), cx, cy;
    const double mode = uni(0, 1);
    if (i > 0 && mode < 0.15) {  // nested in the previous one
      hw = phw * 0.4, hd = phd * 0.4, a = pa, cx = px, cy = py;
    } else if (i > 0 && mode < 0.35) {  // sharing the previous one's edge, or touching it
      a = pa, hd = phd;
      const double gap = phw + hw;
      cx = px + gap * std::cos(a), cy = py + gap * std::sin(a);
    } else if (mode < 0.6) {  // on a tile border line or corner
      cx = 64 * std::round(uni(x0, x1) / 64), cy = 64 * std::round(uni(y0, y1) / 64);
      if (uni(0, 1) < 0.5)
        cx += uni(-20, 20);
      else if (uni(0, 1) < 0.5)
        cy += uni(-20, 20);
    } else {
      cx = uni(x0, x1), cy = uni(y0, y1);
    }
    const double m = std::hypot(hw, hd) + 8;  // the blend stays inside the dataset too
    cx = std::clamp(cx, x0 + m, x1 - m), cy = std::clamp(cy, y0 + m, y1 - m);
    px = cx, py = cy, phw = hw, phd = hd, pa = a;
    const double kind = uni(0, 1);
    o << "\n[[edit]]\nid = \"e" << i << "\"\n";
    if (kind < 0.05) {
      o << "kind = \"model\"\nsource = \"arrow_tower.obj\"\nposition = [" << format_fixed(cx, 3)
        << ", " << format_fixed(cy, 3)
        << ", \"terrain\"]\nheading = " << format_fixed(uni(0, 360), 1)
        << "\n\n[edit.clear_footprint]\nheight = \"min\"\nblend = " << format_fixed(uni(0, 3), 2)
        << "\nmargin = " << format_fixed(uni(0, 2), 2) << "\n";
      continue;
    }
    if (kind < 0.7)
      o << "kind = \"flatten\"\nheight = "
        << (uni(0, 1) < 0.5 ? std::string("\"min\"") : format_fixed(uni(40, 90), 2))
        << "\nblend = " << format_fixed(uni(0, 1) < 0.3 ? 0.0 : uni(0.5, 4), 2) << "\n";
    else
      o << "kind = \"offset\"\ndz = " << format_fixed(uni(-3, 3), 2) << "\n";
    o << "\n[edit.footprint]\npolygon = " << polygon(box(cx, cy, hw, hd, a)) << "\n";
  }
  return o.str();
}

// One dataset, one random manifest of 500 edits (seed), built and checked.
void check_seed(const fs::path& dir, const SynthOptions& so, uint64_t seed) {
  const auto& e = *so.extent;
  const std::string text = random_manifest(500, e[0], e[1], e[2], e[3], seed);
  if (const char* keep = std::getenv("R3DM_CITY_PROPERTY_KEEP"))  // to reproduce a failure
    std::ofstream(fs::path(keep) / ("city" + std::to_string(seed) + ".toml")) << text;
  size_t models = 0;
  for (size_t at = text.find("kind = \"model\""); at != std::string::npos;
       at = text.find("kind = \"model\"", at + 1))
    ++models;
  EXPECT_GE(models, 10u);
  Diagnostics d;
  const fs::path manifest = dir / ("city" + std::to_string(seed) + ".toml");
  auto plan = test::plan_manifest(manifest, text, so.out, d);
  ASSERT_TRUE(plan) << d.render();
  EXPECT_EQ(plan->edits.size(), 500u + models) << "each model brings its clear_footprint flatten";
  BuildOptions bo;
  bo.out = dir / ("out" + std::to_string(seed));
  bo.jobs = 2;
  auto r = build(*plan, bo);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_GT(r->vertices_moved, 300u);
  // inspect --check: structure, descriptors, and every border vertex of every tile at every
  // level present in its neighbour at the same height (within 1 mm).
  auto report = inspect(bo.out, true);
  ASSERT_TRUE(report.ok()) << report.status().message();
  for (const Problem& p : report->problems)
    ADD_FAILURE() << "seed " << seed << ": " << p.file << " " << p.node << ": " << p.message;
  EXPECT_EQ(report->levels.size(), 3u);
}

TEST(CityProperty, FiveHundredRandomEditsLeaveNoCrack) {
  const fs::path dir = test::temp_dir("city_property");
  const SynthOptions so = test::small_options(dir / "src");
  auto s = synth(so);
  ASSERT_TRUE(s.ok()) << s.status().message();
  for (const char* f : {"arrow_tower.obj", "arrow_tower.mtl"})
    fs::copy_file(fs::path(R3DM_SOURCE_DIR) / "edits/models" / f, dir / f);
  for (uint64_t seed : {13, 14, 15, 16}) check_seed(dir, so, seed);
}

}  // namespace
}  // namespace r3dm
