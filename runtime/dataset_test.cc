#include "runtime/dataset.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>

#include "tests/test_util.h"

namespace r3dm {
namespace {

TEST(Dataset, InfoRoundTrip) {
  const auto dir = test::temp_dir("dataset_info");
  DatasetInfo a;
  a.software = "r3dm-edit test";
  a.hcs = "EPSG:3006";
  a.vcs = "EPSG:5613";
  a.grid = {10.5, -20.25, 16, 32.0};
  a.root_level = 12;
  a.format = "ive";
  a.roots = {{12, 3, 4}, {12, 3, 5}};
  a.extent.min = {1, 2, 3};
  a.extent.max = {4, 5, 6};
  ASSERT_TRUE(write_dataset_info(dir / "dataset.xml", a).ok());
  auto b = read_dataset_info(dir / "dataset.xml");
  ASSERT_TRUE(b.ok()) << b.status().message();
  EXPECT_EQ(b->hcs, a.hcs);
  EXPECT_EQ(b->vcs, a.vcs);
  EXPECT_EQ(b->grid.origin_x, 10.5);
  EXPECT_EQ(b->grid.origin_y, -20.25);
  EXPECT_EQ(b->grid.leaf_level, 16);
  EXPECT_EQ(b->grid.leaf_size, 32.0);
  EXPECT_EQ(b->root_level, 12);
  EXPECT_EQ(b->format, "ive");
  EXPECT_EQ(b->roots, a.roots);
  EXPECT_EQ(b->extent.max[2], 6);
  EXPECT_EQ(b->file_path({13, 7, 9}), "13/7/map_13_7_9.ive");
  EXPECT_EQ(b->descriptor_path({13, 7, 9}), "13/7/map_13_7_9.xml");
  EXPECT_EQ(b->file_key({16, 7, 9}), (TileKey{15, 3, 4}));
}

TEST(Dataset, DescriptorRoundTrip) {
  const auto dir = test::temp_dir("descriptor");
  TileDescriptor d;
  d.model_link = "map_14_1_2.osgb";
  d.version = "v";
  d.date = "2000-01-01T00:00:00";
  d.hcs = "EPSG:3021";
  d.vcs = "EPSG:5613";
  d.name = "map_14_1_2";
  d.translate = {6476046.0, 1491266.25, -39.801323};
  d.bbox.min = {-64.5625, -64.8125, -25.769241};
  d.bbox.max = {65.0625, 64.8125, -4.507478};
  d.resolution = 0.25;
  DescriptorLevel c;
  c.name = "map_15_2_4";
  c.link = "map_14_1_2.osgb";
  c.resolution = 0.125;
  d.children = {c, c};
  ASSERT_TRUE(write_descriptor(dir / "d.xml", d).ok());
  auto e = read_descriptor(dir / "d.xml");
  ASSERT_TRUE(e.ok()) << e.status().message();
  EXPECT_EQ(e->translate, d.translate);
  EXPECT_EQ(e->bbox.min, d.bbox.min);
  EXPECT_EQ(e->bbox.max, d.bbox.max);
  EXPECT_EQ(e->children.size(), 2u);
  EXPECT_EQ(e->children[1].name, "map_15_2_4");
  EXPECT_EQ(e->children[1].resolution, 0.125);
}

TEST(Dataset, BadFilesGiveMessagesNotCrashes) {
  const auto dir = test::temp_dir("bad_dataset");
  auto write = [&](const std::string& text) {
    std::ofstream(dir / "dataset.xml") << text;
    return read_dataset_info(dir / "dataset.xml");
  };
  EXPECT_FALSE(read_dataset_info(dir / "missing.xml").ok());
  auto r = write("<r3dm_dataset><cs><hcs>EPSG:3006</hcs></cs>");
  ASSERT_FALSE(r.ok());
  r = write("<other/>");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("<r3dm_dataset>"), std::string::npos);
  r = write(
      "<r3dm_dataset "
      "version='1'><software>x</software><cs><hcs>EPSG:3006</hcs></cs><grid><origin>0 nan</origin>"
      "<leaf_level>15</leaf_level><leaf_size>64</leaf_size><root_level>11</root_level></"
      "grid><format>osgb</format>"
      "<extent>0 1 0 1 0 1</extent><roots/></r3dm_dataset>");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("origin"), std::string::npos) << r.status().message();
  r = write(
      "<r3dm_dataset "
      "version='1'><software>x</software><cs><hcs>EPSG:3006</hcs></cs><grid><origin>0 0</origin>"
      "<leaf_level>15</leaf_level><leaf_size>64</leaf_size><root_level>16</root_level></"
      "grid><format>osgb</format>"
      "<extent>0 1 0 1 0 1</extent><roots/></r3dm_dataset>");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("root_level"), std::string::npos) << r.status().message();
  // The build samples outlines at the spacing <synth> gives: out of range is an error.
  for (const std::string synth :
       {"<grid_cells>0</grid_cells>", "<grid_cells>99999999999</grid_cells>",
        "<tin_error>-1</tin_error>", "<tin_error>1e300</tin_error>"}) {
    r = write(
        "<r3dm_dataset "
        "version='1'><software>x</software><cs><hcs>EPSG:3006</hcs></cs><grid><origin>0 0</origin>"
        "<leaf_level>15</leaf_level><leaf_size>64</leaf_size><root_level>12</root_level></"
        "grid><format>osgb</format><extent>0 1 0 1 0 1</extent><synth>" +
        synth + "</synth><roots/></r3dm_dataset>");
    ASSERT_FALSE(r.ok()) << synth;
    EXPECT_NE(r.status().message().find("<synth> needs"), std::string::npos)
        << r.status().message();
  }
}

TEST(Dataset, FormatFixedIsStable) {
  EXPECT_EQ(format_fixed(-0.0), "0.000000");
  EXPECT_EQ(format_fixed(-1e-9), "0.000000");
  EXPECT_EQ(format_fixed(1.5, 2), "1.50");
  EXPECT_EQ(format_fixed(-2.25, 1), "-2.2");       // round-half-even of the binary value, as printf
  EXPECT_EQ(format_fixed(1e300, 2).size(), 304u);  // 301 digits, '.', 2 decimals
}

// format_fixed writes with std::to_chars for speed; its bytes must stay printf's "%.*f" (locks,
// descriptors and plans written by earlier versions are compared byte for byte).
TEST(Dataset, FormatFixedWritesWhatPrintfWrites) {
  std::mt19937_64 rng(11);
  for (int k = 0; k < 200000; ++k) {
    const uint64_t b = rng();
    double v;
    if (k % 3 == 0) {
      std::memcpy(&v, &b, sizeof v);  // any bit pattern
      if (!std::isfinite(v)) continue;
    } else if (k % 3 == 1) {
      v = double(int64_t(b % 2000000000)) / 1000.0 + 0.0005 * double((b >> 50) & 7);
    } else {
      v = std::ldexp(double(b >> 11), -int(b % 80));  // exact ties at every decimal
    }
    const int d = int((b >> 20) % 13);
    std::string want(size_t(std::snprintf(nullptr, 0, "%.*f", d, v)) + 1, '\0');
    want.resize(size_t(std::snprintf(want.data(), want.size(), "%.*f", d, v)));
    if (want.find_first_not_of("-0.") == std::string::npos && want[0] == '-') want.erase(0, 1);
    ASSERT_EQ(format_fixed(v, d), want) << "bits " << b << " decimals " << d;
  }
}

}  // namespace
}  // namespace r3dm

namespace r3dm {
namespace {

std::string dataset_xml(const std::string& hcs, const std::string& roots) {
  return "<r3dm_dataset version='1'><software>x</software><cs><hcs>" + hcs +
         "</hcs></cs><grid><origin>0 0</origin><leaf_level>15</leaf_level><leaf_size>64</"
         "leaf_size><root_level>12</root_level></grid><format>osgb</format><extent>0 1 0 1 0 "
         "1</extent><roots>" +
         roots + "</roots></r3dm_dataset>";
}

TEST(Dataset, ListedRootsMustExistOnceEach) {
  const auto dir = test::temp_dir("dataset_roots");
  test::spit(dir / "12" / "1" / "map_12_1_1.osgb", "x");
  test::spit(dir / "dataset.xml", dataset_xml("EPSG:3006", "<tile>map_12_1_1</tile>"));
  ASSERT_TRUE(Dataset::open(dir).ok());
  test::spit(dir / "dataset.xml",
             dataset_xml("EPSG:3006", "<tile>map_12_1_1</tile>\n<tile>map_12_1_1</tile>"));
  auto r = Dataset::open(dir);
  ASSERT_FALSE(r.ok());
  EXPECT_TRUE(r.status().input());
  EXPECT_NE(r.status().message().find("dataset.xml:2: root tile map_12_1_1 is listed twice"),
            std::string::npos)
      << r.status().message();
  test::spit(dir / "dataset.xml", dataset_xml("EPSG:3006",
                                              "<tile>map_12_1_1</tile><tile>map_12_99999999999999_"
                                              "1</tile>"));
  r = Dataset::open(dir);
  ASSERT_FALSE(r.ok());
  EXPECT_TRUE(r.status().input());
  EXPECT_NE(r.status().message().find("dataset.xml: root tile map_12_99999999999999_1 is listed "
                                      "in <roots> but 12/99999999999999/"
                                      "map_12_99999999999999_1.osgb does not exist"),
            std::string::npos)
      << r.status().message();
}

TEST(Dataset, ACrsThatNamesAFileIsRefused) {
  const auto dir = test::temp_dir("dataset_crs");
  for (const char* hcs : {"+proj=tmerc +ellps=GRS80 +nadgrids=/dev/zero +units=m", "/etc/passwd",
                          "+init=/etc/passwd:x"}) {
    test::spit(dir / "dataset.xml", dataset_xml(hcs, ""));
    auto r = read_dataset_info(dir / "dataset.xml");
    ASSERT_FALSE(r.ok()) << hcs;
    EXPECT_NE(r.status().message().find("<hcs> is not accepted"), std::string::npos)
        << r.status().message();
  }
}

}  // namespace
}  // namespace r3dm
