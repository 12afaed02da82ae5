// The r3dm-edit command as a user runs it: exit codes, messages, fmt and validate behaviour.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tests/test_util.h"

namespace r3dm {
namespace {

namespace fs = std::filesystem;

const std::string kCli = R3DM_CLI;
const std::string kEdits = std::string(R3DM_SOURCE_DIR) + "/edits";

TEST(Cli, UnknownCommandSuggests) {
  std::string out;
  EXPECT_EQ(test::run(kCli + " valdate x.toml", &out), 2);
  EXPECT_NE(out.find("unknown command 'valdate', did you mean 'validate'?"), std::string::npos)
      << out;
  EXPECT_EQ(test::run(kCli, &out), 2);
  EXPECT_EQ(test::run(kCli + " --help", &out), 0);
  EXPECT_NE(out.find("synth"), std::string::npos);
  EXPECT_EQ(test::run(kCli + " synth --bogus", &out), 2);
}

TEST(Cli, ValidateExitCodes) {
  std::string out;
  EXPECT_EQ(
      test::run(kCli + " validate " + kEdits + "/airfield.toml " + kEdits + "/airfield.xml", &out),
      0)
      << out;
  EXPECT_NE(out.find("airfield.toml: ok (5 edit(s))"), std::string::npos) << out;
  const std::string bad =
      std::string(R3DM_SOURCE_DIR) + "/tests/manifests/invalid/unknown_key.toml";
  EXPECT_EQ(test::run(kCli + " validate " + bad, &out), 1);
  EXPECT_NE(out.find("unknown_key.toml:7:1: error: unknown key 'hieght'"), std::string::npos)
      << out;
  EXPECT_EQ(test::run(kCli + " validate", &out), 2);
}

TEST(Cli, FmtCheckAndInPlace) {
  const fs::path dir = test::temp_dir("fmt");
  fs::copy(kEdits, dir / "edits", fs::copy_options::recursive);
  const std::string m = (dir / "edits/offset.toml").string();
  std::string out;
  EXPECT_EQ(test::run(kCli + " fmt --check " + m, &out), 0) << out;
  // Comments are allowed in a canonical file.
  { std::ofstream(m, std::ios::app) << "# reviewed by the survey team\n"; }
  EXPECT_EQ(test::run(kCli + " fmt --check " + m, &out), 0) << out;
  // ... but -i would drop them: refused unless asked.
  EXPECT_EQ(test::run(kCli + " fmt -i " + m, &out), 1);
  EXPECT_NE(out.find("would drop 1 comment(s)"), std::string::npos) << out;
  // A non-canonical file fails the check and is fixed by -i.
  {
    std::ofstream f(dir / "edits/messy.toml");
    f << "crs='EPSG:3006'\nschema_version=1\n[[edit]]\nkind='offset'\nid='x'\ndz=1\nfootprint={"
         "polygon=[[0,0],[10,0],[10,10]]}\n";
  }
  const std::string messy = (dir / "edits/messy.toml").string();
  EXPECT_EQ(test::run(kCli + " fmt --check " + messy, &out), 1);
  EXPECT_NE(out.find("not in canonical form"), std::string::npos) << out;
  EXPECT_EQ(test::run(kCli + " fmt -i " + messy, &out), 0) << out;
  EXPECT_EQ(test::run(kCli + " fmt --check " + messy, &out), 0) << out;
  EXPECT_EQ(test::run(kCli + " fmt -i --to xml " + messy, &out), 0) << out;
  EXPECT_EQ(test::run(kCli + " validate " + (dir / "edits/messy.xml").string(), &out), 0) << out;
  EXPECT_EQ(test::run(kCli + " fmt --check " + (dir / "edits/messy.xml").string(), &out), 0) << out;
}

TEST(Cli, ValidateAgainstADataset) {
  const fs::path dir = test::temp_dir("validate_ds");
  ASSERT_TRUE(synth(test::small_options(dir / "ds")).ok());
  std::ofstream(dir / "in.toml") << "schema_version = 1\ncrs = \"EPSG:3006+5613\"\n\n[[edit]]\nid "
                                    "= \"in\"\nkind = \"offset\"\n"
                                    "dz = 1.0\n\n[edit.footprint]\npolygon = [[536850.0, "
                                    "6475020.0], [536900.0, 6475020.0], [536900.0, 6475060.0]]\n";
  // Far outside, given in RT90: the transformation to the dataset's SWEREF 99 TM must happen.
  std::ofstream(dir / "out.toml")
      << "schema_version = 1\ncrs = \"EPSG:3021\"\n\n[[edit]]\nid = \"far\"\nkind = \"offset\"\n"
         "dz = 1.0\n\n[edit.footprint]\npolygon = [[1490000.0, 7000000.0], [1490100.0, 7000000.0], "
         "[1490100.0, 7000100.0]]\n";
  std::string out;
  EXPECT_EQ(test::run(kCli + " validate --dataset " + (dir / "ds").string() + " " +
                          (dir / "in.toml").string(),
                      &out),
            0)
      << out;
  EXPECT_EQ(test::run(kCli + " validate --dataset " + (dir / "ds").string() + " " +
                          (dir / "out.toml").string(),
                      &out),
            1);
  EXPECT_NE(out.find("lies wholly outside the dataset"), std::string::npos) << out;
}

TEST(Cli, InspectExitCodes) {
  const fs::path dir = test::temp_dir("inspect_cli");
  ASSERT_TRUE(synth(test::small_options(dir / "ds")).ok());
  std::string out;
  EXPECT_EQ(test::run(kCli + " inspect --check " + (dir / "ds").string(), &out), 0) << out;
  EXPECT_NE(out.find("check: ok"), std::string::npos);
  EXPECT_EQ(test::run(kCli + " inspect --json " + (dir / "ds").string(), &out), 0) << out;
  EXPECT_NE(out.find("\"leaf_level\": 15"), std::string::npos) << out;
  for (const auto& e : fs::recursive_directory_iterator(dir / "ds" / "14"))
    if (e.path().extension() == ".osgb") {
      fs::remove(e.path());
      break;
    }
  EXPECT_EQ(test::run(kCli + " inspect --check " + (dir / "ds").string(), &out), 1) << out;
  EXPECT_EQ(test::run(kCli + " inspect " + (dir / "nothing").string(), &out), 3) << out;
}

}  // namespace
}  // namespace r3dm
