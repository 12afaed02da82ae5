// build end to end on the small procedural dataset: heights at every level, bit-identity
// outside, no cracks, all propagation modes, determinism, and a killed build.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>

#include "compiler/resolve.h"
#include "compiler/validate.h"
#include "runtime/exec/tile_work.h"
#include "runtime/executor.h"
#include "runtime/inspect.h"
#include "runtime/kernels/height_ops.h"
#include "runtime/kernels/tin_locator.h"
#include "runtime/synth/synth.h"
#include "runtime/tile_io.h"
#include "tests/test_util.h"

namespace r3dm {
namespace {

namespace fs = std::filesystem;

const std::string kManifest = std::string(test::kPadManifest) + test::kDykeEdit;

class Build : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(test::temp_dir("build"));
    ASSERT_TRUE(synth(test::small_options(*dir_ / "src")).ok());
  }
  static void TearDownTestSuite() { delete dir_; }

  static Plan make_plan(const std::string& text, const std::string& name = "m.toml") {
    Diagnostics d;
    auto p = test::plan_manifest(*dir_ / name, text, *dir_ / "src", d);
    EXPECT_TRUE(p) << d.render();
    return *p;
  }
  static fs::path run(const Plan& p, const std::string& out, int jobs = 1) {
    BuildOptions o;
    o.out = *dir_ / out;
    o.jobs = jobs;
    auto r = build(p, o);
    EXPECT_TRUE(r.ok()) << r.status().message();
    return o.out;
  }
  static std::string problems(const fs::path& ds) {
    auto r = inspect(ds, true);
    if (!r.ok()) return r.status().message();
    std::string s;
    for (const Problem& p : r->problems) s += p.file + " " + p.node + ": " + p.message + "\n";
    return s;
  }
  static fs::path* dir_;
};
fs::path* Build::dir_ = nullptr;

TEST_F(Build, FinestLevelHeightsAndBitIdentityOutside) {
  const Plan p = make_plan(kManifest);
  const fs::path out = run(p, "out");
  EXPECT_EQ(problems(out), "");  // links, names, descriptors, and no cracks at any level
  HeightOp pad, dyke;
  pad.outers = {p.edits[0].polygons[0].outer};
  pad.holes = {{}};
  pad.blend = 6;
  dyke.outers = {p.edits[1].polygons[0].outer};
  dyke.holes = {{}};
  const auto before = test::level_meshes(*dir_ / "src", 15), after = test::level_meshes(out, 15);
  size_t inside = 0, raised = 0, outside = 0;
  size_t thinned = 0;
  for (const auto& [k, a] : after) {
    const TileMesh& b = before.at(k);
    for (size_t v = 0; v < a.vertex_count(); ++v) {
      const double x = a.anchor[0] + a.xyz[3 * v], y = a.anchor[1] + a.xyz[3 * v + 1],
                   z = a.anchor[2] + a.xyz[3 * v + 2];
      if (pad.weight(x, y) == 1.0) {
        EXPECT_LE(std::fabs(z - 70.0), 1e-3) << k.name() << " vertex " << v;
        ++inside;
      }
    }
    // Original vertices by their exact x, y: they keep x, y, u, v; outside every edit, z bit for
    // bit. Only moved vertices on a flat neighbourhood may be gone (thin_flat), never others.
    std::map<std::pair<float, float>, size_t> at;
    for (size_t v = 0; v < a.vertex_count(); ++v) at[{a.xyz[3 * v], a.xyz[3 * v + 1]}] = v;
    for (size_t u = 0; u < b.vertex_count(); ++u) {
      const double x = b.anchor[0] + b.xyz[3 * u], y = b.anchor[1] + b.xyz[3 * u + 1];
      auto it = at.find({b.xyz[3 * u], b.xyz[3 * u + 1]});
      if (it == at.end()) {
        EXPECT_TRUE(pad.weight(x, y) > 0 || dyke.weight(x, y) > 0) << k.name() << " vertex " << u;
        ++thinned;
        continue;
      }
      const size_t v = it->second;
      EXPECT_EQ(std::memcmp(&a.uv[2 * v], &b.uv[2 * u], 2 * sizeof(float)), 0);
      if (dyke.weight(x, y) == 1.0) {
        EXPECT_EQ(a.xyz[3 * v + 2], float(double(b.xyz[3 * u + 2]) + 2.5))
            << "offset adds exactly dz";
        ++raised;
      } else if (pad.weight(x, y) == 0.0 && dyke.weight(x, y) == 0.0) {
        EXPECT_EQ(std::memcmp(&a.xyz[3 * v + 2], &b.xyz[3 * u + 2], sizeof(float)), 0)
            << k.name() << " vertex " << u;
        ++outside;
      }
    }
  }
  EXPECT_GT(thinned, 0u) << "the flattened pad's inside is thinned";
  EXPECT_GT(inside, 20u);
  EXPECT_GT(raised, 0u);
  EXPECT_GT(outside, 100u);
  // Files of tiles outside every influence region are byte-identical (hard links).
  const auto src = test::read_tree(*dir_ / "src"), dst = test::read_tree(out);
  std::set<std::string> rewritten;
  for (const PlanFile& f : p.files)
    rewritten.insert(f.path), rewritten.insert(p.info.descriptor_path(f.key));
  size_t same = 0;
  for (const auto& [path, bytes] : src) {
    if (rewritten.count(path) || path == "dataset.xml") continue;
    ASSERT_TRUE(dst.count(path)) << path;
    EXPECT_TRUE(dst.at(path) == bytes) << path;
    ++same;
  }
  EXPECT_GT(same, 0u);
  EXPECT_TRUE(dst.count("r3dm-edit.lock"));
  EXPECT_NE(dst.at("r3dm-edit.lock").find(p.hash), std::string::npos);
}

TEST_F(Build, EveryLevelFollowsAndModesAgree) {
  std::map<std::string, std::map<TileKey, TileMesh>> coarse;
  for (const std::string mode : {"direct", "raycast", "nearest", "linear"}) {
    std::string text = kManifest;
    text.insert(text.find("blend = 6.0"), "propagate = \"" + mode + "\"\n");
    const fs::path out = run(make_plan(text, mode + ".toml"), "out-" + mode);
    EXPECT_EQ(problems(out), "") << mode;
    coarse[mode] = test::level_meshes(out, 14);
  }
  auto info = Dataset::open(*dir_ / "src");
  const double d14 =
      info->info.grid.tile_size(14) / info->info.grid_cells;  // level 14 sample spacing
  const double tol = info->info.tin_error * d14 * 2;  // that level's TIN error, both surfaces
  HeightOp pad;
  pad.outers = {make_plan(kManifest).edits[0].polygons[0].outer};
  pad.holes = {{}};
  // The level-14 surface inside the pad, at least one sample spacing from its edge (a coarse
  // level follows the outline only at its corners, runtime/kernels/point_insert.h).
  auto surface = [](const TileMesh& m) {
    return std::make_unique<MeshSurface>(exec::load_work(m).mesh);
  };
  size_t checked = 0;
  for (const auto& [k, m] : coarse["direct"]) {
    const auto direct = surface(m);
    std::map<std::string, std::unique_ptr<MeshSurface>> others;
    for (const std::string mode : {"raycast", "nearest", "linear"})
      others[mode] = surface(coarse[mode].at(k));
    const double x0 = m.anchor[0] - 0.5 * info->info.grid.tile_size(14),
                 y0 = m.anchor[1] - 0.5 * info->info.grid.tile_size(14);
    for (double x = x0 + 0.5; x < x0 + info->info.grid.tile_size(14); x += 1.0)
      for (double y = y0 + 0.5; y < y0 + info->info.grid.tile_size(14); y += 1.0) {
        bool deep = true;
        for (double dx : {-d14, d14})
          for (double dy : {-d14, d14}) deep = deep && pad.weight(x + dx, y + dy) == 1.0;
        if (!deep) continue;
        auto z = direct->height(x, y);
        ASSERT_TRUE(z.has_value()) << x << ", " << y;
        EXPECT_NEAR(*z, 70.0, info->info.tin_error * d14)
            << "direct: the operator, followed within level 14's bound";
        for (const std::string mode : {"raycast", "nearest", "linear"}) {
          auto zm = others[mode]->height(x, y);
          ASSERT_TRUE(zm.has_value());
          EXPECT_NEAR(*zm, 70.0, tol) << mode << " at " << x << ", " << y;
        }
        ++checked;
      }
  }
  EXPECT_GT(checked, 50u);
  // nearest and linear are the same method (the kd-tree is only faster).
  for (const auto& [k, m] : coarse["nearest"]) EXPECT_EQ(m.xyz, coarse["linear"].at(k).xyz);
}

// An offset at the coarse levels: deep inside the footprint each level is its own surface as read
// raised by dz, within its bound (the points a level takes of the edit start at its surface as
// read, as their probes did).
TEST_F(Build, AnOffsetRaisesEveryLevelByItsDz) {
  std::string text = test::kPadManifest;  // the pad's footprint, raised instead of flattened
  const std::string flatten = "kind = \"flatten\"\nheight = 70.0";
  text.replace(text.find(flatten), flatten.size(), "kind = \"offset\"\ndz = 7.5");
  const fs::path out = run(make_plan(text, "raise.toml"), "out-raise");
  EXPECT_EQ(problems(out), "");
  auto info = Dataset::open(*dir_ / "src");
  ASSERT_TRUE(info.ok());
  HeightOp pad;
  pad.outers = {make_plan(text, "raise.toml").edits[0].polygons[0].outer};
  pad.holes = {{}};
  size_t checked = 0;
  for (int level : {13, 14}) {
    const double d = info->info.grid.tile_size(level) / info->info.grid_cells;
    const auto src = test::level_meshes(*dir_ / "src", level), dst = test::level_meshes(out, level);
    for (const auto& [k, m] : dst) {
      const MeshSurface after(exec::load_work(m).mesh), before(exec::load_work(src.at(k)).mesh);
      const double x0 = m.anchor[0] - 0.5 * info->info.grid.tile_size(level),
                   y0 = m.anchor[1] - 0.5 * info->info.grid.tile_size(level);
      for (double x = x0 + 0.25; x < x0 + info->info.grid.tile_size(level); x += 0.5)
        for (double y = y0 + 0.25; y < y0 + info->info.grid.tile_size(level); y += 0.5) {
          bool deep = true;
          for (double dx : {-d, d})
            for (double dy : {-d, d}) deep = deep && pad.weight(x + dx, y + dy) == 1.0;
          if (!deep) continue;
          const auto za = after.height(x, y), zb = before.height(x, y);
          ASSERT_TRUE(za && zb);
          EXPECT_NEAR(*za, *zb + 7.5, info->info.tin_error * d)
              << "level " << level << " at " << x << ", " << y;
          ++checked;
        }
    }
  }
  EXPECT_GT(checked, 100u);
}

// Pits on smooth ground: a coarse TIN's triangles span many samples, and those of a vertex a
// pit moves must not sag the ground around it (they did, metres deep tens of metres away), nor
// may an edge between two vertices that two pits moved sag over the ground between them. Beyond
// every blend band and a sample more, each coarse level stays within twice its bound of the
// level as read, wherever that was itself within its bound of the finest surface.
void expect_ground_kept(const fs::path& src, const fs::path& work,
                        const std::vector<std::array<double, 2>>& pits, const std::string& name,
                        size_t min_checked) {
  auto info = Dataset::open(src);
  ASSERT_TRUE(info.ok());
  const int leaf = info->info.grid.leaf_level;
  std::vector<std::unique_ptr<WorldMesh>> keep;
  auto surfaces = [&](const fs::path& ds, int level) {
    std::map<TileKey, std::unique_ptr<MeshSurface>> out;
    for (const auto& [k, m] : test::level_meshes(ds, level)) {
      keep.push_back(std::make_unique<WorldMesh>(exec::load_work(m).mesh));
      out[k] = std::make_unique<MeshSurface>(*keep.back());
    }
    return out;
  };
  auto at = [&](const std::map<TileKey, std::unique_ptr<MeshSurface>>& s, int level, double x,
                double y) -> std::optional<double> {
    auto it = s.find(info->info.grid.key_at(level, x, y));
    return it == s.end() ? std::nullopt : it->second->height(x, y);
  };
  const auto finest = surfaces(src, leaf);
  const double blend = 3.0, hx = 9, hy = 7;  // each pit 18 x 14 m, 12 m deep
  std::string text = "schema_version = 1\ncrs = \"EPSG:3006+5613\"\n";
  for (size_t i = 0; i < pits.size(); ++i) {
    const double cx = pits[i][0], cy = pits[i][1];
    const auto ground = at(finest, leaf, cx, cy);
    ASSERT_TRUE(ground);
    auto pt = [](double x, double y) {
      return "[" + std::to_string(x) + ", " + std::to_string(y) + "]";
    };
    text += "\n[[edit]]\nid = \"pit" + std::to_string(i) +
            "\"\nkind = \"flatten\"\nheight = " + std::to_string(*ground - 12) +
            "\nblend = 3.0\n\n[edit.footprint]\npolygon = [" + pt(cx - hx, cy - hy) + ", " +
            pt(cx + hx, cy - hy) + ", " + pt(cx + hx, cy + hy) + ", " + pt(cx - hx, cy + hy) +
            "]\n";
  }
  Diagnostics d;
  auto p = test::plan_manifest(work / (name + ".toml"), text, src, d);
  ASSERT_TRUE(p) << d.render();
  BuildOptions o;
  o.out = work / ("out-" + name);
  auto r = build(*p, o);
  ASSERT_TRUE(r.ok()) << r.status().message();
  auto checked_ds = inspect(o.out, true);
  ASSERT_TRUE(checked_ds.ok());
  EXPECT_TRUE(checked_ds->problems.empty()) << checked_ds->problems[0].message;
  size_t checked = 0;
  for (int level = info->info.root_level; level < leaf; ++level) {
    const double sp = info->info.grid.tile_size(level) / info->info.grid_cells;
    const double bound = info->info.tin_error * sp;
    const auto before = surfaces(src, level), after = surfaces(o.out, level);
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    for (const auto& c : pits)
      x0 = std::min(x0, c[0]), y0 = std::min(y0, c[1]), x1 = std::max(x1, c[0]),
      y1 = std::max(y1, c[1]);
    for (double x = x0 - 80.1; x < x1 + 80; x += 1.0)
      for (double y = y0 - 80.3; y < y1 + 80; y += 1.0) {
        double beyond = 1e300;  // from the nearest pit's footprint
        for (const auto& c : pits)
          beyond = std::min(beyond, std::max(std::fabs(x - c[0]) - hx, std::fabs(y - c[1]) - hy));
        const auto f = at(finest, leaf, x, y), zs = at(before, level, x, y),
                   zo = at(after, level, x, y);
        if (beyond < blend + 1.5 * sp || !f || !zs || !zo || std::fabs(*zs - *f) > bound) continue;
        EXPECT_NEAR(*zo, *zs, 2 * bound) << "level " << level << " at " << x << ", " << y << ", "
                                         << beyond << " m beyond the nearest footprint";
        ++checked;
      }
  }
  EXPECT_GT(checked, min_checked);
}

TEST_F(Build, CoarseLevelsKeepTheGroundBeyondAnEdit) {
  expect_ground_kept(*dir_ / "src", *dir_, {{536576.0 + 256 + 150.3, 6474752.0 + 256 + 105.7}},
                     "pit", 10000);
}

// A grid of pits across tiles: long coarse edges, some on tile borders, between two of them
// (without the cut from both ends, 29 points sagged by more than twice the bound).
TEST_F(Build, CoarseLevelsKeepTheGroundBetweenEdits) {
  std::vector<std::array<double, 2>> pits;
  for (int i = 0; i < 36; ++i)
    pits.push_back({536832.0 + 12.1 + 37.0 * (i / 6), 6475008.0 + 20.7 + 37.0 * (i % 6)});
  expect_ground_kept(*dir_ / "src", *dir_, pits, "pits", 50000);
}

// Strips flattened across the coarse tiles' borders: on a border, inside a strip (a sample
// and more from its sides), every coarse level meets the strip's height within its bound. A
// border edge is split only by points both tiles compute alike; without the profile along it,
// an edge whose ends lie beyond a strip kept its old height across it (by up to 6 m here).
TEST_F(Build, CoarseBordersFollowAFlattenAcrossThem) {
  auto info = Dataset::open(*dir_ / "src");
  ASSERT_TRUE(info.ok());
  const TileGrid& g = info->info.grid;
  const double bx = 536576.0 + 384, by = 6474752.0 + 384;  // level 14's borders in the middle
  struct Strip {
    double x0, y0, x1, y1, z;
  };
  std::vector<Strip> strips;
  for (int i = 0; i < 5; ++i) {  // across y = by, then across x = bx
    strips.push_back({bx - 110 + 21.3 * i, by - 17.9, bx - 110 + 21.3 * i + 11.5, by + 22.1, 0});
    strips.push_back({bx - 19.7, by + 12.2 + 21.7 * i, bx + 20.3, by + 12.2 + 21.7 * i + 11.5, 0});
  }
  std::string text = "schema_version = 1\ncrs = \"EPSG:3006+5613\"\n";
  for (size_t i = 0; i < strips.size(); ++i) {
    Strip& s = strips[i];
    s.z = 55.0 + double(i);
    auto pt = [](double x, double y) {
      return "[" + std::to_string(x) + ", " + std::to_string(y) + "]";
    };
    text += "\n[[edit]]\nid = \"strip" + std::to_string(i) +
            "\"\nkind = \"flatten\"\nheight = " + std::to_string(s.z) +
            "\nblend = 2.0\n\n[edit.footprint]\npolygon = [" + pt(s.x0, s.y0) + ", " +
            pt(s.x1, s.y0) + ", " + pt(s.x1, s.y1) + ", " + pt(s.x0, s.y1) + "]\n";
  }
  const fs::path out = run(make_plan(text, "strips.toml"), "strips");
  EXPECT_EQ(problems(out), "");
  size_t checked = 0;
  for (int level = info->info.root_level; level < g.leaf_level; ++level) {
    const double sp = g.tile_size(level) / info->info.grid_cells;
    const double bound = info->info.tin_error * sp;
    std::map<TileKey, std::unique_ptr<MeshSurface>> surface;
    std::vector<std::unique_ptr<WorldMesh>> keep;
    for (const auto& [k, m] : test::level_meshes(out, level)) {
      keep.push_back(std::make_unique<WorldMesh>(exec::load_work(m).mesh));
      surface[k] = std::make_unique<MeshSurface>(*keep.back());
    }
    for (const Strip& s : strips)
      for (double t = 0; t <= 1; t += 1.0 / 64) {
        // Along whichever border the strip crosses, both tiles' sides of it.
        const bool across_y = s.y0 < by && s.y1 > by;
        const double x = across_y ? s.x0 + t * (s.x1 - s.x0) : bx;
        const double y = across_y ? by : s.y0 + t * (s.y1 - s.y0);
        const double inside =
            across_y ? std::min(x - s.x0, s.x1 - x) : std::min(y - s.y0, s.y1 - y);
        if (inside < sp) continue;
        for (double side : {-1e-7, 1e-7}) {
          const double qx = across_y ? x : x + side, qy = across_y ? y + side : y;
          auto it = surface.find(g.key_at(level, qx, qy));
          ASSERT_NE(it, surface.end());
          const auto z = it->second->height(qx, qy);
          ASSERT_TRUE(z);
          EXPECT_NEAR(*z, s.z, bound + 1e-3) << "level " << level << " at " << qx << ", " << qy;
          ++checked;
        }
      }
  }
  EXPECT_GT(checked, 200u);
}

TEST_F(Build, DeterministicForAnyJobCount) {
  const Plan p = make_plan(kManifest);
  const auto a = test::read_tree(run(p, "j1", 1)), b = test::read_tree(run(p, "j2", 2)),
             c = test::read_tree(run(p, "j2b", 2));
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [path, bytes] : a) {
    EXPECT_TRUE(b.at(path) == bytes) << path << " differs between -j1 and -j2";
    EXPECT_TRUE(c.at(path) == bytes) << path << " differs between two runs";
  }
}

TEST_F(Build, KilledBuildLeavesThePreviousOutputAndRerunMatches) {
  const fs::path m = *dir_ / "kill.toml";
  std::ofstream(m) << kManifest;
  const std::string cli =
      std::string(R3DM_CLI) + " build -q " + m.string() + " --dataset " + (*dir_ / "src").string();
  std::string out;
  ASSERT_EQ(test::run(cli + " --out " + (*dir_ / "whole").string(), &out), 0) << out;
  // A previous output at --out, then a build killed after two files.
  ASSERT_EQ(test::run(cli + " --out " + (*dir_ / "killed").string(), &out), 0) << out;
  const auto previous = test::read_tree(*dir_ / "killed");
  // (--clean: an incremental build would keep every file, and reach no second file to be killed at)
  EXPECT_NE(test::run("R3DM_TEST_ABORT_AFTER_FILES=2 " + cli + " --clean --out " +
                          (*dir_ / "killed").string(),
                      &out),
            0);
  EXPECT_TRUE(test::read_tree(*dir_ / "killed") == previous)
      << "the killed build touched the previous output";
  ASSERT_EQ(test::run(cli + " --out " + (*dir_ / "killed").string(), &out), 0) << out;
  auto killed = test::read_tree(*dir_ / "killed"), whole = test::read_tree(*dir_ / "whole");
  killed.erase("r3dm-edit.explain.json"), whole.erase("r3dm-edit.explain.json");  // how, not what
  EXPECT_TRUE(killed == whole);
}

TEST_F(Build, RefusesOutputsInsideTheSourceAndForeignFolders) {
  const Plan p = make_plan(kManifest);
  BuildOptions o;
  o.out = *dir_ / "src" / "out";
  auto r = build(p, o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("inside the source"), std::string::npos);
  fs::create_directories(*dir_ / "mine");
  std::ofstream(*dir_ / "mine" / "notes.txt") << "keep";
  o.out = *dir_ / "mine";
  EXPECT_FALSE(build(p, o).ok());
  EXPECT_TRUE(fs::exists(*dir_ / "mine" / "notes.txt"));
}

}  // namespace
}  // namespace r3dm
