// Property test of issue 13: hundreds of random edit polygons of mixed kinds (flatten, offset,
// model with clear_footprint) that overlap, nest, touch, share edges and cross tile borders and
// corners; after the build, inspect --check is clean at every level (no cracks: every border
// vertex of a tile exists in its neighbour, at the same height), and the finest surface is the
// source's beyond every edit and the target inside a flatten (check_surface).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "runtime/dataset.h"
#include "runtime/exec/tile_work.h"
#include "runtime/executor.h"
#include "runtime/inspect.h"
#include "runtime/kernels/geom2.h"
#include "runtime/kernels/height_ops.h"
#include "runtime/kernels/tin_locator.h"
#include "runtime/tile_io.h"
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

// The finest tiles of a dataset, as surfaces in world coordinates.
std::map<TileKey, std::unique_ptr<MeshSurface>> finest_surfaces(const fs::path& dir, int level) {
  std::map<TileKey, std::unique_ptr<MeshSurface>> out;
  for (const auto& [k, mesh] : test::level_meshes(dir, level))
    out[k] = std::make_unique<MeshSurface>(exec::load_work(mesh).mesh);
  return out;
}

// The ground as users see it, at 20000 random points of the finest level:
//  - where no edit reaches (beyond every footprint and blend band by 1 cm) the surface is the
//    source's: within 2 mm (float storage) at 99 % of the points, and nowhere further than
//    the thinning budget (half the level's TIN bound: a triangle thinned in a band may still
//    reach past the band's outer edge where that edge ran through another edit's footprint);
//  - inside a single flatten footprint (by 1 cm, no other edit near) it is the target (1 mm).
// Checks the surface, not only the vertices: a triangle that a missing boundary or thinning
// stretched across a footprint's or a band's edge shows here.
void check_surface(const Plan& plan, const fs::path& src, const fs::path& out, uint64_t seed) {
  const TileGrid& g = plan.info.grid;
  const auto a = finest_surfaces(src, g.leaf_level), b = finest_surfaces(out, g.leaf_level);
  std::vector<std::pair<HeightOp, const FlattenOp*>> ops;
  for (const PlanEdit& e : plan.edits) {
    const FlattenOp* f = e.as<FlattenOp>();
    const OffsetOp* o = e.as<OffsetOp>();
    if (!f && !o) continue;
    HeightOp op;
    for (const PlanPolygon& p : e.polygons)
      op.outers.push_back(p.outer), op.holes.push_back(p.holes);
    op.blend = (f ? f->blend : o->blend) + 0.01;
    ops.push_back({op, f && f->mode == FlattenMode::kBoth ? f : nullptr});
  }
  const double budget = 0.5 * plan.info.tin_error * plan.info.sample_spacing(g.leaf_level);
  std::mt19937_64 rng(seed);
  const auto& ext = plan.info.extent;
  std::uniform_real_distribution<double> ux(ext.min[0] + 0.01, ext.max[0] - 0.01),
      uy(ext.min[1] + 0.01, ext.max[1] - 0.01);
  size_t outside = 0, moved = 0, flat = 0;
  for (int i = 0; i < 20000; ++i) {
    const double x = ux(rng), y = uy(rng);
    const TileKey k = g.key_at(g.leaf_level, x, y);
    if (!a.count(k) || !b.count(k)) continue;
    std::vector<size_t> near;
    for (size_t j = 0; j < ops.size(); ++j)
      if (ops[j].first.weight(x, y) > 0) near.push_back(j);
    const auto z0 = a.at(k)->height(x, y), z1 = b.at(k)->height(x, y);
    ASSERT_TRUE(z0 && z1) << x << ", " << y;
    if (near.empty()) {
      ++outside;
      moved += std::fabs(*z1 - *z0) > 2e-3;
      ASSERT_LE(std::fabs(*z1 - *z0), budget)
          << "seed " << seed << ": ground no edit reaches moved at " << x << ", " << y;
    } else if (near.size() == 1 && ops[near[0]].second) {
      HeightOp in = ops[near[0]].first;  // 1 cm inside: the footprint grown by -1 cm
      in.blend = 0;
      bool deep = in.weight(x, y) == 1;
      for (const auto& r : in.outers)
        for (size_t q = 0; q < r.size() && deep; ++q)
          deep = seg_dist2({x, y}, r[q], r[(q + 1) % r.size()]) >= 1e-4;
      if (!deep) continue;
      const FlattenOp& f = *ops[near[0]].second;
      ++flat;
      ASSERT_NEAR(*z1, f.a * x + f.b * y + f.c, 1e-3)
          << "seed " << seed << ": flattened ground off its target at " << x << ", " << y;
    }
  }
  EXPECT_GT(outside, 2000u);
  EXPECT_LE(moved, outside / 100) << "seed " << seed << ": ground no edit reaches moved > 2 mm";
  EXPECT_GT(flat, 200u);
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
  EXPECT_GT(r->vertices_moved, 200u);
  // inspect --check: structure, descriptors, and every border vertex of every tile at every
  // level present in its neighbour at the same height (within 1 mm).
  auto report = inspect(bo.out, true);
  ASSERT_TRUE(report.ok()) << report.status().message();
  for (const Problem& p : report->problems)
    ADD_FAILURE() << "seed " << seed << ": " << p.file << " " << p.node << ": " << p.message;
  EXPECT_EQ(report->levels.size(), 3u);
  check_surface(*plan, so.out, bo.out, seed);
}

TEST(CityProperty, FiveHundredRandomEditsLeaveNoCrack) {
  const fs::path dir = test::temp_dir("city_property");
  const SynthOptions so = test::small_options(dir / "src");
  auto s = synth(so);
  ASSERT_TRUE(s.ok()) << s.status().message();
  for (const char* f : {"arrow_tower.obj", "arrow_tower.mtl"})
    fs::copy_file(fs::path(R3DM_SOURCE_DIR) / "edits/models" / f, dir / f);
  for (uint64_t seed : {13, 14, 15, 16})
    if (!std::getenv("R3DM_CITY_SEED") || std::to_string(seed) == std::getenv("R3DM_CITY_SEED"))
      check_seed(dir, so, seed);
}

}  // namespace
}  // namespace r3dm
