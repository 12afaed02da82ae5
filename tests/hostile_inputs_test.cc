// Regressions from a red-team pass over the inputs (manifest CRS, GeoJSON, dataset.xml, XML
// manifests, huge but valid footprints, command-line ranges): each case once hung, read a file
// it was never given, took minutes or said the wrong thing.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "tests/test_util.h"

namespace r3dm {
namespace {

namespace fs = std::filesystem;

const std::string kCli = R3DM_CLI;

// The pad's manifest with its top-level crs replaced.
std::string with_crs(const std::string& crs) {
  std::string text = test::kPadManifest;
  const std::string from = "crs = \"EPSG:3006+5613\"";
  text.replace(text.find(from), from.size(), "crs = \"" + crs + "\"");
  return text;
}

class HostileInputs : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(test::temp_dir("hostile_inputs"));
    ASSERT_TRUE(synth(test::small_options(*dir_ / "src")).ok());
    ASSERT_EQ(::mkfifo((*dir_ / "fifo.bin").c_str(), 0600), 0);
  }
  static void TearDownTestSuite() { delete dir_; }
  // The CLI in the test folder; a hang shows as exit 124.
  static int cli(const std::string& args, std::string* log) {
    return test::cli_in(*dir_, args, log);
  }
  static fs::path copy_source(const std::string& name) {
    return test::fresh_copy(*dir_ / "src", *dir_ / name);
  }
  // dataset.xml of a copy of the source with `from` replaced by `to`.
  static void edit_dataset_xml(const fs::path& ds, const std::string& from, const std::string& to) {
    std::string x = test::slurp(ds / "dataset.xml");
    const size_t at = x.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    x.replace(at, from.size(), to);
    fs::remove(ds / "dataset.xml");  // (a hard link in some copies: never written through)
    test::spit(ds / "dataset.xml", x);
  }
  static fs::path* dir_;
};
fs::path* HostileInputs::dir_ = nullptr;

TEST_F(HostileInputs, ACrsThatNamesAFileIsRefusedNotOpened) {
  const std::string fifo = (*dir_ / "fifo.bin").string();
  test::spit(*dir_ / "crs.wkt", "EPSG:3006");
  std::string log;
  for (const std::string& crs :
       {"+proj=tmerc +lon_0=15 +k=0.9996 +x_0=500000 +ellps=GRS80 +nadgrids=" + fifo + " +units=m",
        "+init=" + fifo + ":foo", fifo, (*dir_ / "crs.wkt").string()}) {
    test::spit(*dir_ / "crs.toml", with_crs(crs));
    EXPECT_EQ(cli("validate crs.toml --dataset src", &log), 1) << crs << "\n" << log;
    EXPECT_NE(log.find("crs.toml:2:7: error: CRS '" + crs + "' is not accepted"), std::string::npos)
        << log;
  }
  // A GeoJSON's crs member: GDAL would open the grid while opening the file.
  test::spit(*dir_ / "g.geojson",
             "{\"type\":\"FeatureCollection\",\"crs\":{\"type\":\"name\",\"properties\":{\"name\":"
             "\"+proj=tmerc +lon_0=15 +k=0.9996 +x_0=500000 +ellps=GRS80 +nadgrids=" +
                 fifo +
                 " +units=m\"}},\"features\":[{\"type\":\"Feature\",\"properties\":{},"
                 "\"geometry\":{\"type\":\"Polygon\",\"coordinates\":[[[536870,6475040],[536930,"
                 "6475047],[536925,6475101],[536870,6475040]]]}}]}");
  test::spit(*dir_ / "g.toml",
             "schema_version = 1\ncrs = \"EPSG:3006+5613\"\n\n[[edit]]\nid = \"g\"\nkind = "
             "\"offset\"\ndz = 1\n\n[edit.footprint]\ngeojson = \"g.geojson\"\n");
  EXPECT_EQ(cli("validate g.toml", &log), 1) << log;
  EXPECT_NE(log.find("error: GeoJSON 'g.geojson': its \"crs\" member"), std::string::npos) << log;
  // The dataset's own CRS.
  const fs::path ds = copy_source("hcsgrid");
  edit_dataset_xml(ds, "<hcs>EPSG:3006</hcs>",
                   "<hcs>+proj=tmerc +lon_0=15 +k=0.9996 +x_0=500000 +ellps=GRS80 +nadgrids=" +
                       fifo + " +units=m</hcs>");
  test::spit(*dir_ / "m.toml", test::kPadManifest);
  EXPECT_EQ(cli("validate m.toml --dataset hcsgrid", &log), 1) << log;
  EXPECT_NE(log.find("<hcs> is not accepted"), std::string::npos) << log;
  EXPECT_EQ(cli("build -q m.toml --dataset hcsgrid --out hcsout", &log), 1) << log;
  EXPECT_EQ(cli("inspect hcsgrid", &log), 1) << log;
  EXPECT_FALSE(fs::exists(*dir_ / "hcsout" / "dataset.xml"));
}

TEST_F(HostileInputs, AFootprintOfAContinentPlansInSeconds) {
  // 2000 km a side around the 256 m dataset (inside the documented coordinate range): plan
  // walked all 1e9 finest tiles of its box.
  const double cx = 536960, cy = 6475136, h = 1e6;
  char poly[300];
  std::snprintf(poly, sizeof poly, "[[%.1f, %.1f], [%.1f, %.1f], [%.1f, %.1f], [%.1f, %.1f]]",
                cx - h, cy - h, cx + h, cy - h, cx + h, cy + h, cx - h, cy + h);
  test::spit(*dir_ / "wide.toml",
             "schema_version = 1\ncrs = \"EPSG:3006+5613\"\n\n[[edit]]\nid "
             "= \"wide\"\nkind = \"offset\"\ndz = 1\n\n[edit.footprint]\n"
             "polygon = " +
                 std::string(poly) + "\n");
  std::string log;
  EXPECT_EQ(cli("plan wide.toml --dataset src", &log), 0) << log;
  // Counted as before: the 16 tiles of the dataset exist, the rest of the box's do not.
  EXPECT_NE(log.find("edit 'wide' lies partly outside the dataset: 976687121 of its 976687137 "
                     "finest-level tiles do not exist"),
            std::string::npos)
      << log;
  EXPECT_EQ(cli("validate wide.toml --dataset src", &log), 0) << log;
  // A footprint a few tiles beyond the dataset still counts the missing tiles.
  test::spit(*dir_ / "edge.toml",
             "schema_version = 1\ncrs = \"EPSG:3006+5613\"\n\n[[edit]]\nid = \"edge\"\nkind = "
             "\"offset\"\ndz = 1\n\n[edit.footprint]\npolygon = [[536900, 6475100], [537200, "
             "6475100], [537200, 6475200], [536900, 6475200]]\n");
  EXPECT_EQ(cli("plan edge.toml --dataset src", &log), 0) << log;
  EXPECT_NE(
      log.find("lies partly outside the dataset: 6 of its 15 finest-level tiles do not exist"),
      std::string::npos)
      << log;
}

TEST_F(HostileInputs, ExitCodesSayWhoseFaultItIs) {
  std::string log;
  // A malformed dataset.xml is bad input (1), like a corrupt tile; not an I/O failure (3).
  const fs::path bad = copy_source("truncated");
  edit_dataset_xml(bad, "</r3dm_dataset>", "");
  EXPECT_EQ(cli("inspect truncated", &log), 1) << log;
  test::spit(*dir_ / "m.toml", test::kPadManifest);
  EXPECT_EQ(cli("build -q m.toml --dataset truncated --out t_out", &log), 1) << log;
  // Roots listed twice, or listed and missing, are errors when the dataset is opened.
  const fs::path dup = copy_source("duproots");
  const std::string xml = test::slurp(dup / "dataset.xml");
  const size_t a = xml.find("<tile>"), b = xml.find("</tile>");
  ASSERT_LT(a, b);
  const std::string root = xml.substr(a + 6, b - a - 6);
  edit_dataset_xml(dup, "<roots>", "<roots><tile>" + root + "</tile>");
  EXPECT_EQ(cli("inspect duproots", &log), 1) << log;
  EXPECT_NE(log.find("root tile " + root + " is listed twice"), std::string::npos) << log;
  const fs::path missing = copy_source("missingroot");
  const std::string far = root.substr(0, root.find('_', 4)) + "_99999999999999_1";  // map_L_...
  edit_dataset_xml(missing, "<roots>", "<roots><tile>" + far + "</tile>");
  EXPECT_EQ(cli("build -q m.toml --dataset missingroot --out m_out", &log), 1) << log;
  EXPECT_NE(log.find("root tile " + far + " is listed in <roots> but"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(*dir_ / "m_out" / "dataset.xml"));
  // Option ranges are a bad command line (2).
  EXPECT_EQ(cli("synth -q --levels 30 --out s1", &log), 2) << log;
  EXPECT_NE(log.find("--levels must be between 2 and 12"), std::string::npos) << log;
  EXPECT_EQ(cli("synth -q --grid-cells 100000 --out s2", &log), 2) << log;
  EXPECT_FALSE(fs::exists(*dir_ / "s2"));
  EXPECT_EQ(cli("snapshot src --out p.png --pixel nan", &log), 2) << log;
  EXPECT_NE(log.find("--pixel must be a finite number"), std::string::npos) << log;
}

}  // namespace
}  // namespace r3dm
