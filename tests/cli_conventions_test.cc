// The command behaves as GIS users expect from GDAL and osgviewer: -V, -q, -v, progress in logs,
// suggestions for misspelt flags, one exit status per cause, a viewer entry point.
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

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

// Runs with stdout and stderr captured apart (stderr is a pipe, not a terminal).
int run2(const std::string& args, std::string& out, std::string& err, const fs::path& dir) {
  const int rc = test::run("{ " + kCli + " " + args + " >" + q(dir / "out.txt") + " 2>" +
                           q(dir / "err.txt") + "; }");
  std::ifstream o(dir / "out.txt"), e(dir / "err.txt");
  std::ostringstream so, se;
  so << o.rdbuf();
  se << e.rdbuf();
  out = so.str();
  err = se.str();
  return rc;
}

const char* kSmallSynth = " --levels 3 --extent 536832 6475008 537088 6475264";

class CliConventions : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(test::temp_dir("cli_conventions"));
    ASSERT_TRUE(synth(test::small_options(*dir_ / "ds")).ok());
  }
  static const fs::path& dir() { return *dir_; }
  static fs::path ds() { return *dir_ / "ds"; }
  static fs::path* dir_;
};
fs::path* CliConventions::dir_ = nullptr;

TEST_F(CliConventions, VersionNamesTheLibrariesAndHelpListsIt) {
  std::string out;
  for (const char* flag : {" -V", " --version"}) {
    ASSERT_EQ(test::run(kCli + flag, &out), 0) << out;
    EXPECT_EQ(out.rfind("r3dm-edit 0.", 0), 0u) << out;
    for (const char* lib : {"\nOpenSceneGraph 3.", "\nPROJ ", "\nGDAL "})
      EXPECT_NE(out.find(lib), std::string::npos) << out;
  }
  ASSERT_EQ(test::run(kCli + " --help", &out), 0);
  EXPECT_NE(out.find("-V, --version"), std::string::npos) << out;
  EXPECT_NE(out.find("-q, --quiet"), std::string::npos) << out;
}

TEST_F(CliConventions, QuietPrintsNothingOnSuccessAndErrorsOnFailure) {
  std::string out, err;
  EXPECT_EQ(run2("-q synth --out " + q(dir() / "quiet") + kSmallSynth, out, err, dir()), 0) << err;
  EXPECT_EQ(out + err, "");
  EXPECT_EQ(run2("synth -q --force --out " + q(dir() / "quiet") + kSmallSynth, out, err, dir()), 0)
      << err;
  EXPECT_EQ(out + err, "");
  const std::string good = std::string(R3DM_SOURCE_DIR) + "/edits/offset.toml";
  EXPECT_EQ(run2("validate -q --dataset " + q(ds()) + " " + good, out, err, dir()), 0) << err;
  EXPECT_EQ(out + err, "");
  EXPECT_EQ(run2("-q inspect --check " + q(ds()), out, err, dir()), 0) << err;
  EXPECT_EQ(err, "");  // the report itself is the command's output, the progress is gone
  EXPECT_EQ(run2("-q inspect " + q(dir() / "nowhere"), out, err, dir()), 3);
  EXPECT_NE(err.find("error:"), std::string::npos) << err;
}

TEST_F(CliConventions, ProgressIsOneGdalStyleLineOffATerminalAndABarWithProgress) {
  std::string out, err;
  ASSERT_EQ(run2("synth --out " + q(dir() / "p1") + kSmallSynth, out, err, dir()), 0) << err;
  EXPECT_EQ(err, "synth: 0...10...20...30...40...50...60...70...80...90...100 - done.\n");
  ASSERT_EQ(run2("inspect " + q(ds()), out, err, dir()), 0) << err;
  EXPECT_EQ(err, "inspect: 0...10...20...30...40...50...60...70...80...90...100 - done.\n");
  ASSERT_EQ(run2("--progress synth --out " + q(dir() / "p2") + kSmallSynth, out, err, dir()), 0)
      << err;
  EXPECT_NE(err.find("\rsynth ["), std::string::npos) << err;
  EXPECT_NE(err.find("/s"), std::string::npos) << err;
  EXPECT_NE(err.find("5/5 files"), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;  // one line, redrawn in place
}

TEST_F(CliConventions, OsgNoticesOnlyWithVerbose) {
  std::ofstream(dir() / "bare.obj")
      << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";  // no materials at all
  std::ofstream(dir() / "bare.toml")
      << "schema_version = 1\ncrs = \"EPSG:3006+5613\"\ndataset = \"ds\"\n\n[[edit]]\nid = \"m\"\n"
         "kind = \"model\"\nsource = \"bare.obj\"\nposition = [536900.0, 6475100.0, 60.0]\n";
  std::string out, err;
  ASSERT_EQ(run2("plan " + q(dir() / "bare.toml"), out, err, dir()), 0) << err;
  EXPECT_EQ((out + err).find("material"), std::string::npos) << out << err;
  ASSERT_EQ(run2("plan -v " + q(dir() / "bare.toml"), out, err, dir()), 0) << err;
  EXPECT_NE(err.find("osg: Obj unable to find material"), std::string::npos) << err;
  EXPECT_EQ(out.find("material"), std::string::npos) << out;
}

TEST_F(CliConventions, UnknownFlagsGetTheClosestName) {
  std::string out, err;
  EXPECT_EQ(run2("inspect " + q(ds()) + " --jsn", out, err, dir()), 2);
  EXPECT_NE(err.find("unknown option '--jsn', did you mean '--json'?"), std::string::npos) << err;
  EXPECT_EQ(run2("build m.toml --out x --job 2", out, err, dir()), 2);
  EXPECT_NE(err.find("did you mean '--jobs'?"), std::string::npos) << err;
  EXPECT_EQ(run2("--verbos inspect x", out, err, dir()), 2);
  EXPECT_NE(err.find("did you mean '--verbose'?"), std::string::npos) << err;
}

TEST_F(CliConventions, SnapshotLevelOutOfRangeIsABadCommandLine) {
  std::string out, err;
  EXPECT_EQ(
      run2("snapshot " + q(ds()) + " --out " + q(dir() / "s.png") + " --level 9", out, err, dir()),
      2);
  EXPECT_NE(err.find("--level 9 is outside the dataset's levels 13..15"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(dir() / "s.png"));
}

TEST_F(CliConventions, AMissingOrWrongDatasetIsExit3EverywhereWithAHint) {
  std::ofstream(dir() / "off.toml")
      << "schema_version = 1\ncrs = \"EPSG:3006\"\n\n[[edit]]\nid = \"o\"\nkind = \"offset\"\n"
         "dz = 1.0\n\n[edit.footprint]\npolygon = [[536850.0, 6475020.0], [536900.0, 6475020.0], "
         "[536900.0, 6475060.0]]\n";
  const std::string sub = q(ds() / "14"), m = q(dir() / "off.toml");
  const std::vector<std::string> calls = {
      "inspect " + sub,
      "plan " + m + " --dataset " + sub,
      "build " + m + " --dataset " + sub + " --out " + q(dir() / "never"),
      "validate " + m + " --dataset " + sub,
      "select " + sub + " --bbox 0 0 1 1",
      "extract " + sub + " --bbox 0 0 1 1 --out " + q(dir() / "never.obj"),
      "snapshot " + sub + " --out " + q(dir() / "never.png"),
      "view " + sub};
  for (const std::string& c : calls) {
    std::string out, err;
    EXPECT_EQ(run2(c, out, err, dir()), 3) << c << "\n" << err;
    EXPECT_NE(err.find("not an R3DM dataset (no dataset.xml) \u2014 did you mean " +
                       fs::absolute(ds()).string() + "?"),
              std::string::npos)
        << c << "\n"
        << err;
    EXPECT_EQ(err.find("XML_ERROR"), std::string::npos) << err;
  }
  EXPECT_FALSE(fs::exists(dir() / "never"));
  std::string out, err;
  EXPECT_EQ(run2("plan " + m + " --dataset " + q(dir() / "nowhere"), out, err, dir()), 3) << err;
}

TEST_F(CliConventions, ValidateUsesTheManifestsDatasetAndWarnsAsPlanDoes) {
  // Half of the footprint lies west of the dataset (which starts at x = 536832).
  std::ofstream(dir() / "edge.toml")
      << "schema_version = 1\ncrs = \"EPSG:3006+5613\"\ndataset = \"ds\"\n\n[[edit]]\nid = "
         "\"edge\"\n"
         "kind = \"offset\"\ndz = 1.0\n\n[edit.footprint]\npolygon = [[536700.0, 6475020.0], "
         "[536900.0, 6475020.0], [536900.0, 6475060.0], [536700.0, 6475060.0]]\n";
  std::ofstream(dir() / "far.toml") << "schema_version = 1\ncrs = \"EPSG:3006+5613\"\ndataset = "
                                       "\"ds\"\n\n[[edit]]\nid = \"far\"\n"
                                       "kind = \"offset\"\ndz = 1.0\n\n[edit.footprint]\npolygon = "
                                       "[[100.0, 100.0], [200.0, 100.0], [200.0, 200.0]]\n";
  std::string out, err, plan_err;
  ASSERT_EQ(run2("plan " + q(dir() / "edge.toml"), out, plan_err, dir()), 0) << plan_err;
  const size_t w = plan_err.find("warning: edit 'edge' lies partly outside the dataset");
  ASSERT_NE(w, std::string::npos) << plan_err;
  ASSERT_EQ(run2("validate " + q(dir() / "edge.toml"), out, err, dir()), 0) << err;
  EXPECT_NE(err.find(plan_err.substr(w, plan_err.find('\n', w) - w)), std::string::npos) << err;
  EXPECT_NE(out.find("ok (1 edit(s), 1 warning(s))"), std::string::npos) << out;
  EXPECT_EQ(run2("validate " + q(dir() / "far.toml"), out, err, dir()), 1);
  EXPECT_NE(err.find("lies wholly outside the dataset"), std::string::npos) << err;
  // A dataset named by the key that is not made yet: the manifest alone is checked, with a warning.
  std::ofstream(dir() / "later.toml")
      << "schema_version = 1\ncrs = \"EPSG:3006+5613\"\ndataset = \"not-yet\"\n\n[[edit]]\n"
         "id = \"far\"\nkind = \"offset\"\ndz = 1.0\n\n[edit.footprint]\npolygon = "
         "[[100.0, 100.0], [200.0, 100.0], [200.0, 200.0]]\n";
  EXPECT_EQ(run2("validate " + q(dir() / "later.toml"), out, err, dir()), 0) << err;
  EXPECT_NE(err.find("warning: its dataset does not open"), std::string::npos) << err;
  // --dataset still wins over the key.
  EXPECT_EQ(run2("validate " + q(dir() / "far.toml") + " --dataset " + q(dir() / "nowhere"), out,
                 err, dir()),
            3);
}

TEST_F(CliConventions, ViewStartsOsgviewerOnRootOsgbOrSaysHowToInstallIt) {
  const fs::path bin = dir() / "fakebin";
  fs::create_directories(bin);
  std::ofstream(bin / "osgviewer")
      << "#!/bin/sh\necho \"$@\" > " << q(dir() / "viewer-args.txt") << "\n";
  fs::permissions(bin / "osgviewer", fs::perms::owner_all);
  std::string out;
  ASSERT_EQ(test::run("PATH=" + q(bin) + " " + kCli + " view " + q(ds()), &out), 0) << out;
  std::ifstream a(dir() / "viewer-args.txt");
  std::string args;
  std::getline(a, args);
  EXPECT_EQ(args, (ds() / "root.osgb").string());
  // A dataset without root.osgb (an older one): the root tiles themselves.
  fs::copy(ds(), dir() / "old", fs::copy_options::recursive);
  fs::remove(dir() / "old/root.osgb");
  ASSERT_EQ(test::run("PATH=" + q(bin) + " " + kCli + " view " + q(dir() / "old"), &out), 0) << out;
  EXPECT_NE(out.find("has no root.osgb"), std::string::npos) << out;
  std::ifstream b(dir() / "viewer-args.txt");
  std::getline(b, args);
  EXPECT_EQ(args, (dir() / "old/13/2097/map_13_2097_25293.osgb").string());
  EXPECT_EQ(test::run("PATH=" + q(dir() / "empty") + " " + kCli + " view " + q(ds()), &out), 3);
  EXPECT_NE(out.find("osgviewer is not installed"), std::string::npos) << out;
  EXPECT_NE(out.find("apt-get install openscenegraph"), std::string::npos) << out;
}

}  // namespace
}  // namespace r3dm
