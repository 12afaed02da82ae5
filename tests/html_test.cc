// diff --format html: one self-contained page, opened in headless Chromium (Debian's chromium):
// the screenshot is not blank and every picture of the before/after sliders decoded.
#include <gdal_priv.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "runtime/synth/synth.h"
#include "tests/test_util.h"

namespace r3dm {
namespace {

namespace fs = std::filesystem;
const std::string kCli = R3DM_CLI;

std::string chromium() {
  for (const char* p : {"/usr/bin/chromium", "/usr/bin/chromium-browser"})
    if (fs::exists(p)) return p;
  return "";
}

TEST(DiffHtml, PageRendersInHeadlessChromiumWithItsSliders) {
  const std::string browser = chromium();
  if (browser.empty()) GTEST_SKIP() << "chromium is not installed (./dev installs it)";
  const fs::path dir = test::temp_dir("diff-html");
  ASSERT_TRUE(synth(test::small_options(dir / "src")).ok());
  std::string lowered = std::string(test::kPadManifest) + test::kDykeEdit;
  lowered.replace(lowered.find("height = 70.0"), 13, "height = 66.0");
  std::ofstream(dir / "old.toml") << test::kPadManifest;
  std::ofstream(dir / "new.toml") << lowered;
  std::string out;
  const std::string cd = "cd '" + dir.string() + "' && ";
  ASSERT_EQ(
      test::run(cd + kCli + " diff old.toml new.toml --dataset src --format html --out review.html",
                &out),
      0)
      << out;
  std::ifstream f(dir / "review.html");
  std::stringstream s;
  s << f.rdbuf();
  const std::string page = s.str();
  EXPECT_EQ(page.find("src=\"http"), std::string::npos);  // self-contained
  EXPECT_EQ(page.find("src=\"file"), std::string::npos);
  EXPECT_NE(page.find("id=\"slider-pad\""), std::string::npos);
  EXPECT_NE(page.find("id=\"slider-dyke\""), std::string::npos);
  // The page in the browser: its own count of decoded pictures (2 edits x before, after, dz).
  const std::string flags =
      " --headless --no-sandbox --disable-gpu --hide-scrollbars --window-size=1000,1200 ";
  const std::string url = "file://" + (dir / "review.html").string();
  ASSERT_EQ(
      test::run("timeout 120 " + browser + flags + "--dump-dom '" + url + "' 2>/dev/null", &out),
      0);
  EXPECT_NE(out.find("data-pictures-loaded=\"6\""), std::string::npos) << out.substr(0, 400);
  ASSERT_EQ(test::run("timeout 120 " + browser + flags + "--screenshot='" +
                      (dir / "shot.png").string() + "' '" + url + "' >/dev/null 2>&1"),
            0);
  GDALAllRegister();
  std::unique_ptr<GDALDataset> shot(GDALDataset::Open((dir / "shot.png").c_str(), GDAL_OF_RASTER));
  ASSERT_TRUE(shot);
  const int w = shot->GetRasterXSize(), h = shot->GetRasterYSize();
  std::vector<uint8_t> rgb(size_t(w) * size_t(h) * 3);
  int bands[3] = {1, 2, 3};
  ASSERT_EQ(shot->RasterIO(GF_Read, 0, 0, w, h, rgb.data(), w, h, GDT_Byte, 3, bands, 3, w * 3, 1,
                           nullptr),
            CE_None);
  std::set<uint32_t> colours;
  size_t white = 0, greenish = 0;
  for (size_t i = 0; i < rgb.size(); i += 3) {
    colours.insert(uint32_t(rgb[i]) << 16 | uint32_t(rgb[i + 1]) << 8 | rgb[i + 2]);
    white += rgb[i] > 250 && rgb[i + 1] > 250 && rgb[i + 2] > 250;
    greenish += rgb[i + 1] > rgb[i] + 10 && rgb[i + 1] > rgb[i + 2];  // the hillshade's terrain
  }
  EXPECT_GT(colours.size(), 200u);  // not blank
  EXPECT_LT(white, size_t(w) * size_t(h) * 9 / 10);
  EXPECT_GT(greenish, size_t(w) * size_t(h) / 50);  // the slider's terrain picture is on screen
}

}  // namespace
}  // namespace r3dm
