// Pictures a reviewer can trust: snapshot's --zrange (an untouched pixel keeps its colour between
// before and after), models drawn, world files and .prj, the format by extension; and diff
// --images: before/after/dz of every added or changed edit, georeferenced.
#include <gdal_priv.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "runtime/synth/synth.h"
#include "tests/test_util.h"

namespace r3dm {
namespace {

namespace fs = std::filesystem;
const std::string kCli = R3DM_CLI;

using test::slurp;

// RGB of pixel (x, y) of a picture, read back through GDAL.
std::array<int, 3> pixel(const fs::path& file, int x, int y) {
  GDALAllRegister();
  std::unique_ptr<GDALDataset> d(
      GDALDataset::Open(file.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY));
  EXPECT_TRUE(d) << file;
  std::array<int, 3> c{-1, -1, -1};
  if (!d) return c;
  for (int b = 0; b < 3; ++b) {
    uint8_t v = 0;
    if (d->GetRasterBand(b + 1)->RasterIO(GF_Read, x, y, 1, 1, &v, 1, 1, GDT_Byte, 0, 0) == CE_None)
      c[b] = v;
  }
  return c;
}

class Pictures : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(test::temp_dir("pictures"));
    ASSERT_TRUE(synth(test::small_options(*dir_ / "src")).ok());
    const fs::path models = fs::path(R3DM_SOURCE_DIR) / "edits/models";
    fs::copy_file(models / "arrow_tower.obj", *dir_ / "arrow_tower.obj");
    fs::copy_file(models / "arrow_tower.mtl", *dir_ / "arrow_tower.mtl");
  }
  static void TearDownTestSuite() { delete dir_; }
  static int cli(const std::string& args, std::string* out = nullptr) {
    return test::run("cd '" + dir_->string() + "' && " + kCli + " " + args, out);
  }
  static fs::path* dir_;
};
fs::path* Pictures::dir_ = nullptr;

const char* const kTower = R"(
[[edit]]
id = "tower"
kind = "model"
source = "arrow_tower.obj"
position = [537000.0, 6475200.0, "terrain"]
)";

TEST_F(Pictures, SnapshotFixedRangeModelsWorldFileAndFormat) {
  std::ofstream(*dir_ / "m.toml") << std::string(test::kPadManifest) + kTower;
  std::string out;
  ASSERT_EQ(cli("build m.toml --dataset src --out built", &out), 0) << out;
  const std::string area = " --bbox 536960 6475120 537040 6475240 --pixel 1 --zrange 40 90";
  ASSERT_EQ(cli("snapshot src --out before.png" + area, &out), 0) << out;
  ASSERT_EQ(cli("snapshot built --out after.png" + area, &out), 0) << out;
  // Far from both edits (x 536965, y 6475125 is pixel 5, 115): the same colour.
  EXPECT_EQ(pixel(*dir_ / "before.png", 5, 115), pixel(*dir_ / "after.png", 5, 115));
  // The tower stands at pixel (40, 40): drawn over the ground there.
  const auto g = pixel(*dir_ / "before.png", 40, 40), t = pixel(*dir_ / "after.png", 40, 40);
  EXPECT_NE(g, t);
  // World file: 1 m pixels, the centre of the top-left pixel; .prj names the CRS.
  EXPECT_EQ(slurp(*dir_ / "after.pgw"),
            "1.000000\n0.0\n0.0\n-1.000000\n536960.500000\n6475239.500000\n");
  EXPECT_NE(slurp(*dir_ / "after.prj").find("SWEREF99 TM"), std::string::npos);
  ASSERT_EQ(cli("snapshot built --out after.jpg" + area, &out), 0) << out;
  EXPECT_EQ(slurp(*dir_ / "after.jpg").substr(0, 2), "\xFF\xD8");  // JPEG, not PNG
  EXPECT_TRUE(fs::exists(*dir_ / "after.jgw"));
  EXPECT_EQ(cli("snapshot built --out after.gif" + area, &out), 2) << out;
  EXPECT_NE(out.find("pictures are .png or .jpg, not '.gif'"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(*dir_ / "after.gif"));
  EXPECT_EQ(cli("snapshot built --out x.png --zrange 5 1", &out), 2) << out;
}

TEST_F(Pictures, DiffImagesOfEveryAddedOrChangedEdit) {
  std::string lowered = test::kPadManifest;
  lowered.replace(lowered.find("height = 70.0"), 13, "height = 66.0");
  std::ofstream(*dir_ / "old.toml") << test::kPadManifest;
  std::ofstream(*dir_ / "new.toml") << lowered + kTower;
  std::string out;
  ASSERT_EQ(
      cli("diff old.toml new.toml --dataset src --images pics --format markdown --out review.md",
          &out),
      0)
      << out;
  for (const char* id : {"pad", "tower"})
    for (const char* k : {"before", "after", "dz"})
      for (const char* ext : {".png", ".pgw", ".prj"})
        EXPECT_TRUE(fs::exists(*dir_ / "pics" / (std::string(id) + "-" + k + ext)))
            << id << k << ext;
  const std::string md = slurp(*dir_ / "review.md");
  EXPECT_NE(md.find("![dz](pics/pad-dz.png)"), std::string::npos) << md;
  // The pad was lowered 4 m: the middle of its dz picture is blue (cut), the tower's after
  // picture differs from its before one where the tower stands.
  GDALAllRegister();
  std::unique_ptr<GDALDataset> d(
      GDALDataset::Open((*dir_ / "pics/pad-dz.png").c_str(), GDAL_OF_RASTER));
  ASSERT_TRUE(d);
  const int w = d->GetRasterXSize(), h = d->GetRasterYSize();
  const auto mid = pixel(*dir_ / "pics/pad-dz.png", w / 2, h / 2);
  EXPECT_GT(mid[2], mid[0] + 60) << mid[0] << " " << mid[1] << " " << mid[2];
  std::unique_ptr<GDALDataset> t(
      GDALDataset::Open((*dir_ / "pics/tower-after.png").c_str(), GDAL_OF_RASTER));
  ASSERT_TRUE(t);
  const int tw = t->GetRasterXSize() / 2, th = t->GetRasterYSize() / 2;
  EXPECT_NE(pixel(*dir_ / "pics/tower-before.png", tw, th),
            pixel(*dir_ / "pics/tower-after.png", tw, th));
  // Same inputs, same bytes.
  const std::string first = test::sha_tree(*dir_ / "pics");
  ASSERT_EQ(cli("diff old.toml new.toml --dataset src --images pics", &out), 0) << out;
  EXPECT_EQ(test::sha_tree(*dir_ / "pics"), first);
  EXPECT_EQ(cli("diff old.toml new.toml --images pics", &out), 2) << out;  // needs --dataset
  EXPECT_EQ(cli("diff old.toml new.toml --dataset src --images src/pics", &out), 1) << out;
  EXPECT_FALSE(fs::exists(*dir_ / "src/pics"));
}

}  // namespace
}  // namespace r3dm
