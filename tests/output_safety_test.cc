// The edited dataset is what a viewer sees, and the source is never touched: paging through
// OSG's own pager, path spelling and relocation, symbolic links, staging names, corrupt input.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <osgDB/ReadFile>
#include <osgDB/WriteFile>

#include "runtime/pager_check.h"
#include "runtime/sha256.h"
#include "tests/test_util.h"

namespace r3dm {
namespace {

namespace fs = std::filesystem;

const std::string kCli = R3DM_CLI;

// Two edits that touch every level of the small dataset, one with a blend.
const std::string kManifest = std::string(test::kPadManifest) + test::kDykeEdit;

// A project folder: proj/src (the dataset) and proj/m.toml.
fs::path make_project(const std::string& name) {
  const fs::path dir = test::temp_dir(name);
  EXPECT_TRUE(synth(test::small_options(dir / "proj" / "src")).ok());
  std::ofstream(dir / "proj" / "m.toml") << kManifest;
  return dir;
}

using test::sha_tree;

int build_in(const fs::path& cwd, const std::string& args, std::string* out = nullptr) {
  return test::run("cd '" + cwd.string() + "' && " + kCli + " build -q " + args, out);
}

TEST(Pager, BuiltOutputPagesOnlyItselfFromAnyFolder) {
  const fs::path dir = make_project("pager");
  std::string log;
  ASSERT_EQ(build_in(dir / "proj", "m.toml --dataset src --out out", &log), 0) << log;
  auto r = page_like_a_viewer(dir / "proj" / "out");
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_TRUE(r->opened_outside.empty()) << r->opened_outside.front();
  EXPECT_TRUE(r->problems.empty()) << r->problems.front();
  EXPECT_EQ(r->files_paged, 6u);  // root.osgb, 1 root tile file, 4 level-14 files (with the leaves)
  EXPECT_EQ(r->transforms.size(), 21u);  // 1 + 4 + 16 tiles: every level reached
  // inspect --check pages the same way, from another working folder.
  EXPECT_EQ(
      test::run("cd / && " + kCli + " inspect --check " + (dir / "proj" / "out").string(), &log), 0)
      << log;
}

TEST(Pager, AFileThatKeepsItsSourceDatabasePathIsCaught) {
  // What builds did before: a file read from src and written with osgDB as it was keeps
  // DatabasePath = src's folder, so a viewer of out pages the source's finer levels.
  const fs::path dir = make_project("pager_bad");
  std::string log;
  ASSERT_EQ(build_in(dir / "proj", "m.toml --dataset src --out out", &log), 0) << log;
  const std::string rel = "13/2097/map_13_2097_25293.osgb";
  ASSERT_TRUE(fs::exists(dir / "proj" / "src" / rel)) << "fixture layout changed";
  osg::ref_ptr<osg::Node> n = osgDB::readRefNodeFile((dir / "proj" / "src" / rel).string());
  ASSERT_TRUE(n);
  fs::remove(dir / "proj" / "out" / rel);
  ASSERT_TRUE(osgDB::writeNodeFile(*n, (dir / "proj" / "out" / rel).string()));
  auto r = page_like_a_viewer(dir / "proj" / "out");
  ASSERT_TRUE(r.ok());
  ASSERT_FALSE(r->opened_outside.empty());
  EXPECT_NE(r->opened_outside.front().find("/proj/src/"), std::string::npos)
      << r->opened_outside.front();
  EXPECT_NE(test::run(kCli + " inspect --check " + (dir / "proj" / "out").string(), &log), 0)
      << log;
  EXPECT_NE(log.find("outside the dataset"), std::string::npos) << log;
}

TEST(Reproducible, PathSpellingAndRelocationGiveTheSameBytes) {
  const fs::path dir = make_project("spelling");
  const fs::path proj = dir / "proj";
  std::string log;
  ASSERT_EQ(build_in(proj, "m.toml --dataset src --out a", &log), 0) << log;
  ASSERT_EQ(build_in(proj, "./m.toml --dataset ./src/ --out b", &log), 0) << log;
  ASSERT_EQ(build_in("/",
                     (proj / "m.toml").string() + " --dataset " + (proj / "src").string() +
                         " --out " + (dir / "c").string(),
                     &log),
            0)
      << log;
  // The whole project moved elsewhere (and built through a symbolic link to it).
  fs::copy(proj, dir / "moved", fs::copy_options::recursive);
  fs::remove_all(dir / "moved" / "a"), fs::remove_all(dir / "moved" / "b");
  fs::create_directory_symlink(dir / "moved", dir / "link");
  ASSERT_EQ(build_in(dir / "link", "m.toml --dataset src --out d", &log), 0) << log;
  const std::string a = sha_tree(proj / "a");
  EXPECT_EQ(sha_tree(proj / "b"), a);
  EXPECT_EQ(sha_tree(dir / "c"), a);
  EXPECT_EQ(sha_tree(dir / "moved" / "d"), a);
  // A comment in the manifest changes no hash: the lock file is the same too.
  std::ofstream(proj / "m.toml", std::ios::app) << "# reviewed\n";
  ASSERT_EQ(build_in(proj, "m.toml --dataset src --out e", &log), 0) << log;
  EXPECT_EQ(sha_tree(proj / "e"), a);
  std::string lock_a, lock_e;
  test::run("cat " + (proj / "a" / "r3dm-edit.lock").string(), &lock_a);
  test::run("cat " + (proj / "e" / "r3dm-edit.lock").string(), &lock_e);
  EXPECT_EQ(lock_a, lock_e);
  // The manifest's own `dataset` key spelled three ways: where the source is, not what it is.
  const std::string text = test::slurp(proj / "m.toml");
  const size_t at = text.find('\n') + 1;
  std::string first;
  int n = 0;
  for (const std::string& d :
       {std::string("src"), std::string("./src/"), (proj / "src").string()}) {
    const std::string name = "k" + std::to_string(n++);
    test::spit(proj / "k.toml", text.substr(0, at) + "dataset = \"" + d + "\"\n" + text.substr(at));
    ASSERT_EQ(build_in(proj, "k.toml --out " + name, &log), 0) << log;
    if (first.empty()) first = sha_tree(proj / name);
    EXPECT_EQ(sha_tree(proj / name), first) << d;
  }
}

TEST(SourceSafety, SymlinkedTileOutsideTheSourceIsRefused) {
  const fs::path dir = make_project("symlink");
  const fs::path proj = dir / "proj";
  // An untouched file of the source replaced by a link to a file outside it.
  const std::string rel = "14/4194/map_14_4194_50587.osgb";
  ASSERT_TRUE(fs::exists(proj / "src" / rel)) << "fixture layout changed";
  fs::copy_file(proj / "src" / rel, dir / "outside.osgb");
  const std::string outside_before = sha256_file(dir / "outside.osgb");
  fs::remove(proj / "src" / rel);
  fs::create_symlink(dir / "outside.osgb", proj / "src" / rel);
  std::string log;
  EXPECT_EQ(build_in(proj, "m.toml --dataset src --out out", &log), 1) << log;
  EXPECT_NE(log.find("outside the source dataset"), std::string::npos) << log;
  EXPECT_NE(log.find("map_14_4194_50587.osgb"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(proj / "out"));
  EXPECT_EQ(sha256_file(dir / "outside.osgb"), outside_before);
  // A link inside the source is followed as the file it names.
  fs::remove(proj / "src" / rel);
  fs::rename(dir / "outside.osgb", proj / "src" / "kept.osgb");
  fs::create_symlink("../../kept.osgb", proj / "src" / rel);
  EXPECT_EQ(build_in(proj, "m.toml --dataset src --out out", &log), 0) << log;
  EXPECT_FALSE(fs::is_symlink(proj / "out" / rel));
  EXPECT_EQ(sha256_file(proj / "out" / rel), sha256_file(proj / "src" / "kept.osgb"));
}

TEST(SourceSafety, SourceNamedLikeStagingIsNeverDeleted) {
  const fs::path dir = make_project("staging_names");
  const fs::path proj = dir / "proj";
  for (const std::string name : {".out.r3dm-staging", ".out.r3dm-staging.old",
                                 ".out.r3dm-staging-1-abc", ".out.r3dm-old-1-abc"}) {
    fs::remove_all(proj / "out");
    fs::copy(proj / "src", proj / name, fs::copy_options::recursive);
    const std::string before = sha_tree(proj / name);
    std::string log;
    EXPECT_EQ(build_in(proj, "m.toml --dataset " + name + " --out out", &log), 0)
        << name << ": " << log;
    EXPECT_EQ(build_in(proj, "m.toml --dataset " + name + " --out out", &log), 0)
        << name << ": " << log;
    ASSERT_TRUE(fs::exists(proj / name)) << name << " was deleted";
    EXPECT_EQ(sha_tree(proj / name), before) << name;
  }
}

TEST(SourceSafety, ExtractRefusesAnOutputInsideADataset) {
  const fs::path dir = make_project("extract_into");
  const fs::path proj = dir / "proj";
  std::string log;
  ASSERT_EQ(build_in(proj, "m.toml --dataset src --out out", &log), 0) << log;
  const std::string src_sha = sha_tree(proj / "src");
  const std::string target = (proj / "out" / "14" / "4194" / "map_14_4194_50587.osgb").string();
  EXPECT_NE(test::run(kCli + " extract " + (proj / "src").string() +
                          " --bbox 536900 6475050 536910 6475060 --out " + target,
                      &log),
            0);
  EXPECT_NE(log.find("inside the dataset"), std::string::npos) << log;
  EXPECT_EQ(sha_tree(proj / "src"), src_sha);
}

// extract writes every file it makes (the .flt's textures and their .attr files, the .obj's
// .mtl) beside --out, nothing into the working folder.
TEST(SourceSafety, ExtractWritesItsSideFilesBesideTheOutput) {
  const fs::path dir = make_project("extract_litter");
  fs::create_directories(dir / "cwd");
  std::string log;
  for (const std::string ext : {".flt", ".obj"}) {
    ASSERT_EQ(test::run("cd '" + (dir / "cwd").string() + "' && " + kCli + " extract " +
                            (dir / "proj" / "src").string() +
                            " --bbox 536900 6475050 536910 6475060 --out " +
                            (dir / "x" / ("sculpt" + ext)).string(),
                        &log),
              0)
        << log;
    EXPECT_TRUE(fs::is_empty(dir / "cwd")) << ext << ": files in the working folder";
  }
  const auto out = test::read_tree(dir / "x");
  EXPECT_TRUE(out.count("sculpt.flt") && out.count("sculpt.obj") && out.count("sculpt.mtl"));
  size_t attr = 0, png = 0;
  for (const auto& [path, bytes] : out)
    attr += path.size() > 5 && path.substr(path.size() - 5) == ".attr",
        png += path.size() > 4 && path.substr(path.size() - 4) == ".png";
  EXPECT_GT(png, 0u);
  EXPECT_GT(attr, 0u);
}

// Any file r3dm-edit writes replaces its path instead of writing into it: a hard link to it
// elsewhere (a source file linked into an output) keeps its bytes.
TEST(SourceSafety, SnapshotReplacesAHardLinkedPathInsteadOfWritingThroughIt) {
  const fs::path dir = make_project("snapshot_link");
  std::ofstream(dir / "precious.png") << "user bytes";
  fs::create_hard_link(dir / "precious.png", dir / "snap.png");
  std::string log;
  ASSERT_EQ(test::run(kCli + " snapshot " + (dir / "proj" / "src").string() + " --out " +
                          (dir / "snap.png").string(),
                      &log),
            0)
      << log;
  EXPECT_EQ(test::read_tree(dir).at("precious.png"), "user bytes");
  EXPECT_EQ(test::read_tree(dir).at("snap.png").substr(1, 3), "PNG");
}

}  // namespace
}  // namespace r3dm
