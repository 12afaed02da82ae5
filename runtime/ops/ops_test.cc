// The kinds' runtime units through the plan: JSON keys, content hashing, and the properties the
// resolver and the executor ask them for.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "runtime/kernels/boundary_insert.h"
#include "runtime/plan.h"
#include "tests/test_util.h"

namespace r3dm {
namespace {

namespace fs = std::filesystem;

PlanEdit with(EditOp op) {
  PlanEdit e;
  e.id = "e";
  e.source = "m.toml:3:1";
  e.polygons = {PlanPolygon{{{0, 0}, {10, 0}, {10, 10}}, {}}};
  e.bbox = {0, 0, 10, 10};
  e.op = std::move(op);
  return e;
}

// The keys of a one-level JSON object, in order.
std::vector<std::string> keys_of(const std::string& json) {
  std::vector<std::string> out;
  int depth = 0;
  for (size_t i = 0; i < json.size(); ++i) {
    const char c = json[i];
    if (c == '{' || c == '[') ++depth;
    if (c == '}' || c == ']') --depth;
    if (c == '"' && depth == 1) {
      const size_t end = json.find('"', i + 1);
      if (json.compare(end + 1, 1, ":") == 0) out.push_back(json.substr(i + 1, end - i - 1));
      i = end;
    }
  }
  return out;
}

TEST(Ops, EachKindWritesItsKeysBetweenTheCommonOnes) {
  using V = std::vector<std::string>;
  EXPECT_EQ(keys_of(plan_edit_text(with(FlattenOp{}))),
            (V{"id", "kind", "polygons", "blend", "propagate", "mode", "height_rule", "target",
               "height_samples", "bbox"}));
  EXPECT_EQ(keys_of(plan_edit_text(with(OffsetOp{}))),
            (V{"id", "kind", "polygons", "blend", "propagate", "dz", "bbox"}));
  EXPECT_EQ(keys_of(plan_edit_text(with(PatchOp{}))),
            (V{"id", "kind", "polygons", "blend", "propagate", "patch_file", "origin", "bbox"}));
  EXPECT_EQ(keys_of(plan_edit_text(with(ModelOp{}))),
            (V{"id", "kind", "model_file", "position", "grid_heading", "z_from_terrain",
               "placement", "min_level", "simplify_ratio", "simplify_error", "bbox"}));
}

TEST(Ops, EnumsAreWrittenAsTheManifestsWords) {
  FlattenOp f;
  f.mode = FlattenMode::kCut;
  f.propagate = Propagation::kNearest;
  f.rule = HeightRule::kMedian;
  const std::string t = plan_edit_text(with(f));
  EXPECT_NE(t.find("\"mode\": \"cut\""), std::string::npos) << t;
  EXPECT_NE(t.find("\"propagate\": \"nearest\""), std::string::npos) << t;
  EXPECT_NE(t.find("\"height_rule\": \"median\""), std::string::npos) << t;
  EXPECT_EQ(t.find("m.toml"), std::string::npos) << "content only: no source position";
}

TEST(Ops, InputFilesCountByContentNotByPath) {
  const fs::path dir = test::temp_dir("ops");
  fs::create_directories(dir / "other");
  std::ofstream(dir / "a.obj") << "v 0 0 0\n";
  std::ofstream(dir / "other" / "b.obj") << "v 0 0 0\n";
  std::ofstream(dir / "c.obj") << "v 1 0 0\n";
  auto text = [&](const fs::path& p) {
    ModelOp m;
    m.file = p.string();
    return plan_edit_text(with(m));
  };
  EXPECT_EQ(text(dir / "a.obj"), text(dir / "other" / "b.obj"));
  EXPECT_NE(text(dir / "a.obj"), text(dir / "c.obj"));
  PatchOp p;
  p.file = (dir / "a.obj").string();
  EXPECT_EQ(ops::input_file(p), p.file);
  EXPECT_EQ(ops::input_file(FlattenOp{}), "");
}

TEST(Ops, PropertiesTheResolverAndTheExecutorAskFor) {
  FlattenOp f;
  f.blend = 3;
  f.a = 0.5, f.c = 10;
  EXPECT_EQ(ops::reach(f), boundary_reach(3.0));
  EXPECT_EQ(ops::target_height(f, 2, 7), 11.0);
  EXPECT_FALSE(ops::reads_finest(f));
  f.propagate = Propagation::kRaycast;
  EXPECT_TRUE(ops::reads_finest(f));
  OffsetOp o;
  EXPECT_FALSE(ops::target_height(o, 0, 0).has_value());
  EXPECT_TRUE(ops::reads_finest(PatchOp{})) << "coarser levels follow a patch's finest change";
  ModelOp m;
  m.position = {5, 6, 7};
  EXPECT_EQ(ops::stands_at(m), (std::array<double, 2>{5, 6}));
  EXPECT_FALSE(ops::stands_at(f).has_value());
  EXPECT_STREQ(with(m).kind(), "model");
  EXPECT_NE(with(m).as<ModelOp>(), nullptr);
  EXPECT_EQ(with(m).as<FlattenOp>(), nullptr);
}

}  // namespace
}  // namespace r3dm
