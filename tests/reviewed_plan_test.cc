// Plan, review, apply: plan --out records every input's content hash; build --plan applies
// exactly that plan, and refuses (exit 1, naming it) when the manifest, an input file or a
// source tile differs now. A comment is not a change.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <osg/Image>
#include <osgDB/WriteFile>
#include <sstream>

#include "runtime/synth/synth.h"
#include "tests/test_util.h"

namespace r3dm {
namespace {

namespace fs = std::filesystem;
const std::string kCli = R3DM_CLI;

// The dyke's footprint from a GeoJSON file (a path input), in the dataset's own CRS.
const char* const kDykeGeojson =
    R"({"type": "FeatureCollection", "crs": {"type": "name", "properties": {"name": "EPSG:3006"}},
 "features": [{"type": "Feature", "properties": {}, "geometry": {"type": "Polygon", "coordinates":
 [[[536990.0, 6475150.0], [537060.0, 6475150.0], [537060.0, 6475170.0], [536990.0, 6475170.0],
   [536990.0, 6475150.0]]]}}]}
)";
const std::string kManifest = std::string(test::kPadManifest) + R"(
[[edit]]
id = "dyke"
kind = "offset"
dz = 2.5

[edit.footprint]
geojson = "dyke.geojson"
)";

using test::spit;

class ReviewedPlan : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(test::temp_dir("reviewed-plan"));
    ASSERT_TRUE(synth(test::small_options(*dir_ / "src")).ok());
  }
  static void TearDownTestSuite() { delete dir_; }
  void SetUp() override {
    spit(*dir_ / "m.toml", kManifest);
    spit(*dir_ / "dyke.geojson", kDykeGeojson);
  }
  static int cli(const std::string& args, std::string* out = nullptr) {
    return test::run("cd '" + dir_->string() + "' && " + kCli + " " + args, out);
  }
  static fs::path* dir_;
};
fs::path* ReviewedPlan::dir_ = nullptr;

TEST_F(ReviewedPlan, AppliesExactlyTheReviewedPlanAndTheSameBytes) {
  std::string out;
  ASSERT_EQ(cli("plan m.toml --dataset src --out plan.json", &out), 0) << out;
  const std::string plan = test::slurp(*dir_ / "plan.json");
  EXPECT_NE(plan.find("\"format\": \"r3dm-edit reviewed plan\""), std::string::npos);
  EXPECT_NE(plan.find("\"dyke.geojson\": \""), std::string::npos) << plan.substr(0, 2000);
  EXPECT_NE(plan.find("\"dataset.xml\": \""), std::string::npos);
  EXPECT_NE(plan.find("map_14_4194_50586"), std::string::npos);  // the pad's finest file
  // A comment and a reformatting change nothing.
  spit(*dir_ / "m.toml", "# reviewed in !42\n" + kManifest);
  ASSERT_EQ(cli("build --plan plan.json --out out-plan", &out), 0) << out;
  ASSERT_EQ(cli("build m.toml --dataset src --out out-direct", &out), 0) << out;
  const std::set<std::string> except = {"r3dm-edit.explain.json"};
  EXPECT_EQ(test::sha_tree(*dir_ / "out-plan", except),
            test::sha_tree(*dir_ / "out-direct", except));
}

TEST_F(ReviewedPlan, RefusesWhatChangedAndNamesIt) {
  std::string out;
  ASSERT_EQ(cli("plan m.toml --dataset src --out plan2.json", &out), 0) << out;
  // The manifest's content.
  std::string changed = kManifest;
  changed.replace(changed.find("dz = 2.5"), 8, "dz = 3.5");
  spit(*dir_ / "m.toml", changed);
  EXPECT_EQ(cli("build --plan plan2.json --out out-refused", &out), 1) << out;
  EXPECT_NE(out.find("the manifest m.toml changed"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(*dir_ / "out-refused"));
  // An input file's content, the manifest unchanged.
  spit(*dir_ / "m.toml", kManifest);
  std::string g = kDykeGeojson;
  g.replace(g.find("6475170.0], [536990.0, 6475170.0]"), 9, "6475180.0");
  spit(*dir_ / "dyke.geojson", g);
  EXPECT_EQ(cli("build --plan plan2.json --out out-refused", &out), 1) << out;
  EXPECT_NE(out.find("input file dyke.geojson changed"), std::string::npos) << out;
  // A source tile the build reads.
  spit(*dir_ / "dyke.geojson", kDykeGeojson);
  fs::copy(*dir_ / "src", *dir_ / "src2", fs::copy_options::recursive);
  ASSERT_EQ(cli("plan m.toml --dataset src2 --out plan3.json", &out), 0) << out;
  const fs::path tile = *dir_ / "src2/14/4194/map_14_4194_50586.osgb";
  ASSERT_TRUE(fs::exists(tile));
  std::ofstream(tile, std::ios::binary | std::ios::app) << "x";
  EXPECT_EQ(cli("build --plan plan3.json --out out-refused", &out), 1) << out;
  EXPECT_NE(out.find("source file 14/4194/map_14_4194_50586.osgb changed"), std::string::npos)
      << out;
  EXPECT_FALSE(fs::exists(*dir_ / "out-refused"));
}

// The body is what a reviewer reads, the hashes what the build checks: a body edited with the
// hashes left as they were would show a plan that is not the one built.
TEST_F(ReviewedPlan, RefusesABodyEditedByHand) {
  std::string out;
  ASSERT_EQ(cli("plan m.toml --dataset src --out plan4.json", &out), 0) << out;
  const std::string plan = test::slurp(*dir_ / "plan4.json");
  const size_t at = plan.find("\"dz\": 2.5");
  ASSERT_NE(at, std::string::npos) << plan.substr(0, 3000);
  std::string edited = plan;
  edited.replace(at, 10, "\"dz\": 100");
  spit(*dir_ / "plan4.json", edited);
  EXPECT_EQ(cli("build --plan plan4.json --out out-edited", &out), 1) << out;
  EXPECT_NE(out.find("is not the one its hashes stand for"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(*dir_ / "out-edited"));
  // Text after a position on its line (what a reviewer reads, no key the build reads).
  const size_t src = plan.find("\"source\": \"");
  ASSERT_NE(src, std::string::npos);
  edited = plan;
  edited.insert(plan.find('"', src + 11) + 1, ", \"note\": \"approved: moves nothing\"");
  spit(*dir_ / "plan4.json", edited);
  EXPECT_EQ(cli("build --plan plan4.json --out out-edited", &out), 1) << out;
  EXPECT_FALSE(fs::exists(*dir_ / "out-edited"));
  // CR line ends (a checkout on Windows) are no edit.
  std::string crlf;
  for (char c : plan) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  spit(*dir_ / "plan4.json", crlf);
  EXPECT_EQ(cli("build -q --plan plan4.json --out out-edited", &out), 0) << out;
}

TEST_F(ReviewedPlan, HostilePlanFilesGetClearErrors) {
  std::string out;
  spit(*dir_ / "bad.json", "{\"format\": ");
  EXPECT_EQ(cli("build --plan bad.json --out o", &out), 1) << out;
  EXPECT_NE(out.find("bad.json: not JSON"), std::string::npos) << out;
  spit(*dir_ / "other.json", "{\"format\": \"something else\", \"version\": 1}");
  EXPECT_EQ(cli("build --plan other.json --out o", &out), 1) << out;
  EXPECT_NE(out.find("not a reviewed plan"), std::string::npos) << out;
  EXPECT_EQ(cli("build --plan src --out o", &out), 1) << out;  // a folder
  EXPECT_EQ(cli("build --out o", &out), 2) << out;
  EXPECT_FALSE(fs::exists(*dir_ / "o"));
}

// The reviewed plan names its manifest and dataset relative to itself: it applies from any
// working folder.
TEST_F(ReviewedPlan, AppliesFromAnyWorkingFolder) {
  fs::create_directories(*dir_ / "review");
  std::string out;
  ASSERT_EQ(cli("plan m.toml --dataset src --out review/plan.json", &out), 0) << out;
  const fs::path elsewhere = test::temp_dir("reviewed-plan-cwd");
  const fs::path built = *dir_ / "from-elsewhere";
  ASSERT_EQ(
      test::run("cd '" + elsewhere.string() + "' && " + kCli + " build --plan '" +
                    (*dir_ / "review/plan.json").string() + "' --out '" + built.string() + "'",
                &out),
      0)
      << out;
  EXPECT_TRUE(fs::exists(built / "r3dm-edit.lock"));
  const std::string plan = test::slurp(*dir_ / "review/plan.json");
  EXPECT_NE(plan.find("\"manifest\": \"../m.toml\""), std::string::npos) << plan.substr(0, 400);
}

// A textured OBJ model's material library and texture are its content: a change to either is
// refused by build --plan and rebuilt by an incremental build, and the texture is the one beside
// the model, whatever image of that name the working folder holds.
TEST_F(ReviewedPlan, AModelsMaterialAndTextureAreItsContent) {
  fs::create_directories(*dir_ / "models");
  auto png = [&](const fs::path& f, unsigned char shade) {
    osg::ref_ptr<osg::Image> im = new osg::Image;
    im->allocateImage(4, 4, 1, GL_RGB, GL_UNSIGNED_BYTE);
    std::fill(im->data(), im->data() + 48, shade);
    ASSERT_TRUE(osgDB::writeImageFile(*im, f.string()));
  };
  png(*dir_ / "models/wall.png", 200);
  spit(*dir_ / "models/box.mtl", "newmtl wall\nKd 1 1 1\nmap_Kd wall.png\n");
  spit(*dir_ / "models/box.obj",
       "mtllib box.mtl\nv 0 0 0\nv 8 0 0\nv 8 6 0\nv 0 6 0\nv 0 0 5\nv 8 0 5\nv 8 6 5\nv 0 6 "
       "5\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nusemtl wall\nf 1/1 2/2 6/3 5/4\nf 2/1 3/2 7/3 6/4\n"
       "f 3/1 4/2 8/3 7/4\nf 4/1 1/2 5/3 8/4\nf 5/1 6/2 7/3 8/4\n");
  spit(*dir_ / "box.toml", R"(schema_version = 1
crs = "EPSG:3006+5613"

[[edit]]
id = "box"
kind = "model"
source = "models/box.obj"
position = [536950.0, 6475120.0, "terrain"]
)");
  std::string out;
  ASSERT_EQ(cli("plan box.toml --dataset src --out box-plan.json", &out), 0) << out;
  ASSERT_EQ(cli("build -q box.toml --dataset src --out box-out", &out), 0) << out;
  const auto first = test::read_tree(*dir_ / "box-out");
  // Another image of the same name in the working folder changes nothing.
  fs::create_directories(*dir_ / "cwd");
  png(*dir_ / "cwd/wall.png", 10);
  ASSERT_EQ(test::run("cd '" + (*dir_ / "cwd").string() + "' && " + kCli +
                          " build -q --clean ../box.toml --dataset ../src --out ../box-cwd",
                      &out),
            0)
      << out;
  const std::set<std::string> except = {"r3dm-edit.explain.json", "r3dm-edit.lock"};
  EXPECT_EQ(test::sha_tree(*dir_ / "box-cwd", except), test::sha_tree(*dir_ / "box-out", except));
  for (int change = 0; change < 2; ++change) {
    if (change == 0)
      png(*dir_ / "models/wall.png", 90);
    else
      spit(*dir_ / "models/box.mtl", "newmtl wall\nKd 1 0 0\nmap_Kd wall.png\n");
    EXPECT_EQ(cli("build --plan box-plan.json --out box-refused", &out), 1) << change << out;
    EXPECT_NE(out.find(std::string("input file models/box.obj reads ") +
                       (change == 0 ? "wall.png" : "box.mtl") + " changed"),
              std::string::npos)
        << out;
    ASSERT_EQ(cli("build box.toml --dataset src --out box-out", &out), 0) << out;
    EXPECT_EQ(out.find("0 rebuilt"), std::string::npos) << change << out;
    ASSERT_EQ(cli("build -q --clean box.toml --dataset src --out box-clean", &out), 0) << out;
    EXPECT_EQ(test::sha_tree(*dir_ / "box-out", except),
              test::sha_tree(*dir_ / "box-clean", except))
        << change;
  }
  EXPECT_FALSE(test::read_tree(*dir_ / "box-out") == first);
  EXPECT_FALSE(fs::exists(*dir_ / "box-refused"));
}

}  // namespace
}  // namespace r3dm
