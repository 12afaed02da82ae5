#include "runtime/crs_name.h"

#include <gtest/gtest.h>
#include <proj.h>

namespace r3dm {
namespace {

std::string wkt_of(const char* code) {
  PJ_CONTEXT* ctx = proj_context_create();
  PJ* pj = proj_create(ctx, code);
  const char* opts[] = {"MULTILINE=NO", nullptr};
  std::string out = proj_as_wkt(ctx, pj, PJ_WKT2_2019, opts);
  proj_destroy(pj);
  proj_context_destroy(ctx);
  return out;
}

TEST(CrsName, CodeAndName) {
  EXPECT_EQ(crs_display_name("EPSG:2994"), "EPSG:2994 (NAD83(HARN) / Oregon GIC Lambert (ft))");
  EXPECT_EQ(crs_display_name("EPSG:3006+5613"), "EPSG:3006+5613 (SWEREF99 TM + RH2000 height)");
  EXPECT_EQ(crs_display_name(""), "");
}

TEST(CrsName, WktGetsItsCodeNotItsText) {
  const std::string wkt = wkt_of("EPSG:2994");
  ASSERT_GT(wkt.size(), 500u);
  EXPECT_EQ(crs_display_name(wkt), "EPSG:2994 (NAD83(HARN) / Oregon GIC Lambert (ft))");
}

TEST(CrsName, UnidentifiedWktIsItsName) {
  std::string wkt = wkt_of("EPSG:3006");
  const std::string from = "\"SWEREF99 TM\"";
  wkt.replace(wkt.find(from), from.size(), "\"my local TM\"");
  // Drop the identifier so only the name is left to show.
  wkt.erase(wkt.rfind(",ID["), std::string::npos);
  wkt += "]";
  const std::string name = crs_display_name(wkt);
  EXPECT_TRUE(name == "my local TM" || name.ends_with("(my local TM)")) << name;
  EXPECT_LT(name.size(), 40u);
}

TEST(CrsName, UnreadableTextIsShortened) {
  const std::string junk(200, 'x');
  EXPECT_EQ(crs_display_name(junk).size(), 60u);
}

}  // namespace
}  // namespace r3dm
