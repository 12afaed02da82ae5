// build end to end on datasets synthesized from the real DEMs in ../shared/data (skipped
// without it): a flatten in international feet, a pile of building footprints.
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

// A dataset synthesized from a real DEM into dir/src (small textures).
SynthOptions real_options(const std::string& dem, const fs::path& dir) {
  SynthOptions o;
  o.out = dir / "src";
  o.dem = dem;
  o.texture_size = 32;
  o.jobs = 2;
  return o;
}

// A real DEM in international feet: the manifest is in EPSG:2994 (feet) too, the dataset in
// the same projection converted to metres; PROJ does the conversion.
TEST(BuildReal, AutzenFeetFlatten) {
  const std::string dem = test::shared_data("autzen/autzen_trim_dsm_3ft.tif");
  if (dem.empty()) GTEST_SKIP() << "../shared/data not present";
  const fs::path dir = test::temp_dir("build_autzen");
  const SynthOptions o = real_options(dem, dir);
  ASSERT_TRUE(synth(o).ok());
  Diagnostics d;
  auto p = test::plan_manifest(
      dir / "m.toml",
      "schema_version = 1\ncrs = \"EPSG:2994\"\n\n[[edit]]\nid = \"field\"\nkind = \"flatten\"\n"
      "height = \"median\"\nblend = 3.0\n\n[edit.footprint]\npolygon = [[636500.0, 849150.0], "
      "[636700.0, 849150.0], [636700.0, 849300.0], [636500.0, 849300.0]]\n",
      o.out, d);
  ASSERT_TRUE(p) << d.render();
  // 200 ft = 60.96 m: the footprint arrives in metres.
  const auto& ring = p->edits[0].polygons[0].outer;
  double w = 0;
  for (const auto& q : ring) w = std::max(w, q[0] - ring[0][0]);
  EXPECT_NEAR(w, 60.96, 1e-3);
  BuildOptions bo;
  bo.out = dir / "out";
  bo.jobs = 2;
  ASSERT_TRUE(build(*p, bo).ok());
  auto r = inspect(bo.out, true);
  ASSERT_TRUE(r.ok());
  std::string probs;
  for (const Problem& pr : r->problems) probs += pr.file + " " + pr.node + ": " + pr.message + "\n";
  EXPECT_EQ(probs, "");
  HeightOp op;
  op.outers = {ring};
  op.holes = {{}};
  size_t inside = 0;
  for (const auto& e : fs::recursive_directory_iterator(bo.out)) {
    if (e.path().extension() != ".osgb") continue;
    auto n = read_node(e.path());
    for (auto& [name, t] : find_transforms(n->get())) {
      auto k = TileKey::parse(name);
      if (!k || k->level != 15) continue;
      auto mesh = read_tile_mesh(*t);
      for (size_t v = 0; v < mesh->vertex_count(); ++v)
        if (op.weight(mesh->anchor[0] + mesh->xyz[3 * v], mesh->anchor[1] + mesh->xyz[3 * v + 1]) ==
            1.0) {
          EXPECT_NEAR(mesh->xyz[3 * v + 2], std::get<FlattenOp>(p->edits[0].op).c, 1e-3);
          ++inside;
        }
    }
  }
  EXPECT_GT(inside, 10u);
}

// A red-team pile on the IGN LiDAR HD DSM: 50 nested, touching and overlapping flattens and
// offsets (tests/manifests/ign_pile.toml). Along one edge of the plane flatten e587 the boundary
// pass crossed more than 4096 slivers of near-coincident edges, gave up, and left a 1.9 m dent
// inside the flattened pad (inspect --check saw nothing). Every finest-level sample of e587's
// footprint, 1 cm in from its edge and more, must be on its plane.
TEST(BuildReal, IgnPileKeepsEveryFootprintEdge) {
  const std::string dem = test::shared_data("ign_lidarhd/ign_lidarhd_dsm_0.5m.tif");
  if (dem.empty()) GTEST_SKIP() << "../shared/data not present";
  const fs::path dir = test::temp_dir("build_ign_pile");
  const SynthOptions o = real_options(dem, dir);
  ASSERT_TRUE(synth(o).ok());
  Diagnostics d;
  auto p = plan_manifest_file(std::string(R3DM_SOURCE_DIR) + "/tests/manifests/ign_pile.toml",
                              o.out.string(), d);
  ASSERT_TRUE(p) << d.render();
  BuildOptions bo;
  bo.out = dir / "out";
  bo.jobs = 2;
  auto built = build(*p, bo);
  ASSERT_TRUE(built.ok()) << built.status().message();
  size_t e = p->edits.size();
  for (size_t i = 0; i < p->edits.size(); ++i)
    if (p->edits[i].id == "e587") e = i;
  ASSERT_LT(e, p->edits.size());
  const FlattenOp& f = std::get<FlattenOp>(p->edits[e].op);
  const auto& ring = p->edits[e].polygons[0].outer;
  HeightOp inner;  // the footprint 1 cm in: its inside is what must be on the plane
  inner.outers = {ring};
  inner.holes = {{}};
  const int leaf = p->info.grid.leaf_level;
  std::vector<std::unique_ptr<WorldMesh>> keep;
  std::map<TileKey, std::unique_ptr<MeshSurface>> finest;
  for (const auto& [k, m] : test::level_meshes(bo.out, leaf)) {
    keep.push_back(std::make_unique<WorldMesh>(exec::load_work(m).mesh));
    finest[k] = std::make_unique<MeshSurface>(*keep.back());
  }
  const std::array<double, 4> b = inner.bounds();
  double worst = 0;
  size_t checked = 0;
  for (double x = b[0] + 0.013; x < b[2]; x += 0.1)
    for (double y = b[1] + 0.017; y < b[3]; y += 0.1) {
      bool deep = inner.weight(x, y) == 1.0;
      for (double dx : {-0.01, 0.01})
        for (double dy : {-0.01, 0.01}) deep = deep && inner.weight(x + dx, y + dy) == 1.0;
      auto it = finest.find(p->info.grid.key_at(leaf, x, y));
      if (!deep || it == finest.end()) continue;
      const auto z = it->second->height(x, y);
      ASSERT_TRUE(z);
      worst = std::max(worst, std::fabs(*z - (f.a * x + f.b * y + f.c)));
      ++checked;
    }
  EXPECT_GT(checked, 40000u);
  EXPECT_LT(worst, 1e-3) << "e587's flattened pad is off its plane";
}

}  // namespace
}  // namespace r3dm
