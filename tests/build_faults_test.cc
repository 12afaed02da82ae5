// A build under stress: faults injected at every write, fsync and rename; kills there; several
// builds to one OUT at once; a full disk; corrupt source tiles. Always the previous OUT or the
// complete new one, never a mix, and the source untouched.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <osgDB/ReadFile>
#include <osgDB/WriteFile>

#include "runtime/sha256.h"
#include "runtime/tile_io.h"
#include "tests/test_util.h"

namespace r3dm {
namespace {

namespace fs = std::filesystem;

const std::string kCli = R3DM_CLI;

const char* kPad = test::kPadManifest;
const char* kDyke = test::kDykeEdit;

// (r3dm-edit.explain.json says how OUT was built, kept or rebuilt, not what it holds)
std::string sha_tree(const fs::path& dir) {
  return test::sha_tree(dir, {"r3dm-edit.explain.json"});
}

// Leftovers of ours beside OUT: staging, backup, journal (the lock file itself stays).
std::vector<std::string> leftovers(const fs::path& parent) {
  std::vector<std::string> v;
  for (const auto& e : fs::directory_iterator(parent)) {
    const std::string n = e.path().filename().string();
    if (n.find(".r3dm-staging") != std::string::npos || n.find(".r3dm-old") != std::string::npos ||
        n.find(".r3dm-journal") != std::string::npos)
      v.push_back(n);
  }
  return v;
}

class Faults : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(test::temp_dir("faults"));
    ASSERT_TRUE(synth(test::small_options(*dir_ / "src")).ok());
    std::ofstream(*dir_ / "a.toml") << kPad;
    std::ofstream(*dir_ / "b.toml") << kPad << kDyke;
    // The target from the terrain: plan reads the finest tiles under the pad.
    std::string from_terrain = kPad;
    from_terrain.replace(from_terrain.find("height = 70.0"), 13, "height = \"min\"");
    std::ofstream(*dir_ / "c.toml") << from_terrain;
    std::string log;
    ASSERT_EQ(build("a.toml", "prev", &log), 0) << log;
    ASSERT_EQ(build("b.toml", "ref", &log), 0) << log;
    src_sha_ = new std::string(sha_tree(*dir_ / "src"));
  }
  static void TearDownTestSuite() {
    delete dir_;
    delete src_sha_;
  }
  static int build(const std::string& manifest, const std::string& out, std::string* log,
                   const std::string& env = "") {
    return test::run("cd '" + dir_->string() + "' && " + env + " " + kCli + " build -q " +
                         manifest + " --dataset src --out " + out,
                     log);
  }
  // A copy of the previous build at `out`, then builds into it killed at every step in turn
  // until one leaves the publish half done (its journal there); OUT must exist after every kill
  // (the publish swaps it with the new build in one step). Whether one did.
  static bool interrupt_a_publish(const std::string& out) {
    fs::remove_all(*dir_ / out);
    fs::copy(*dir_ / "prev", *dir_ / out, fs::copy_options::recursive);
    std::string log;
    for (int n = 1; n < 400; ++n) {
      const int rc =
          build("b.toml", "'" + out + "'", &log, "R3DM_FAULT=" + std::to_string(n) + ":kill");
      EXPECT_TRUE(fs::exists(*dir_ / out / "r3dm-edit.lock")) << "step " << n << ": OUT is gone";
      if (rc == 0) return false;
      if (fs::exists(*dir_ / ("." + out + ".r3dm-journal"))) return true;
    }
    return false;
  }
  static fs::path* dir_;
  static std::string* src_sha_;
};
fs::path* Faults::dir_ = nullptr;
std::string* Faults::src_sha_ = nullptr;

// Every step of a build, failed (as a full disk would) and killed: after each, OUT is the
// previous build or the new one, and the next build recovers and equals an uninterrupted one.
TEST_F(Faults, EveryWriteFsyncAndRenameStep) {
  const std::string prev = sha_tree(*dir_ / "prev"), ref = sha_tree(*dir_ / "ref");
  ASSERT_NE(prev, ref);
  for (const char* mode : {"", ":kill"}) {
    int n = 1;
    for (;; ++n) {
      fs::remove_all(*dir_ / "out");
      fs::copy(*dir_ / "prev", *dir_ / "out", fs::copy_options::recursive);
      std::string log;
      const int rc = build("b.toml", "out", &log, "R3DM_FAULT=" + std::to_string(n) + mode);
      if (rc == 0) break;  // past the last step: nothing was injected
      ASSERT_TRUE(rc == 3 || rc == 137) << "step " << n << mode << ": exit " << rc << "\n" << log;
      if (!*mode) {
        EXPECT_NE(log.find("no space left on device"), std::string::npos) << log;
      }
      const std::string now = sha_tree(*dir_ / "out");
      const bool previous = now == prev, complete = now == ref;
      // A kill between the two publish renames leaves OUT absent until the next build.
      const bool between = now == "(absent)" && *mode;
      EXPECT_TRUE(previous || complete || between) << "step " << n << mode << ": OUT is a mix";
      if (!*mode) {
        const auto left = leftovers(*dir_);
        EXPECT_TRUE(left.empty()) << "step " << n << ": a failed build left " << left.front();
      }
      ASSERT_EQ(build("b.toml", "out", &log), 0) << "step " << n << mode << ": " << log;
      EXPECT_EQ(sha_tree(*dir_ / "out"), ref) << "step " << n << mode << ": the rebuild differs";
      const auto left = leftovers(*dir_);
      EXPECT_TRUE(left.empty()) << "step " << n << mode << ": left " << left.front();
      EXPECT_EQ(sha_tree(*dir_ / "src"), *src_sha_)
          << "step " << n << mode << ": the source changed";
    }
    EXPECT_GT(n, 30) << "fewer steps than a build has: the hook is not reached";
  }
}

// A kill between the two publish renames is recovered by the next build, which says so.
TEST_F(Faults, RecoveryIsReported) {
  ASSERT_TRUE(interrupt_a_publish("rec"));
  std::string log;
  // (not -q: recovery is reported unless the user asked for errors only)
  ASSERT_EQ(
      test::run("cd '" + dir_->string() + "' && " + kCli + " build b.toml --dataset src --out rec",
                &log),
      0)
      << log;
  EXPECT_NE(log.find("recovered: "), std::string::npos) << log;
  EXPECT_EQ(sha_tree(*dir_ / "rec"), sha_tree(*dir_ / "ref"));
}

// An OUT whose name has a space: the journal names its folders whole, so a publish killed
// half way is completed by the next build (it was cut at the space: the staging folder was taken
// for a stranger's, the new build thrown away and the previous OUT left beside it for good).
TEST_F(Faults, AnInterruptedPublishOfANameWithASpaceIsRecovered) {
  ASSERT_TRUE(interrupt_a_publish("my rec"));
  std::string log;
  ASSERT_EQ(build("b.toml", "'my rec'", &log), 0) << log;
  EXPECT_EQ(sha_tree(*dir_ / "my rec"), sha_tree(*dir_ / "ref"));
  for (const std::string& l : leftovers(*dir_)) EXPECT_EQ(l.find("my rec"), std::string::npos) << l;
}

TEST_F(Faults, ConcurrentBuildsToOneOut) {
  const std::string ref = sha_tree(*dir_ / "ref");
  for (int round = 0; round < 6; ++round) {
    const int n = round % 2 ? 4 : 2;
    std::string cmd = "cd '" + dir_->string() + "' && rc=0; ";
    for (int i = 0; i < n; ++i)
      cmd += "( " + kCli +
             " build -q b.toml --dataset src --out shared >/dev/null 2>&1 || echo FAIL ) & ";
    cmd += "wait";
    std::string log;
    test::run(cmd, &log);
    EXPECT_EQ(log.find("FAIL"), std::string::npos) << "round " << round << ": a build failed";
    EXPECT_EQ(sha_tree(*dir_ / "shared"), ref)
        << "round " << round << ": OUT is not one complete build";
    EXPECT_EQ(sha_tree(*dir_ / "src"), *src_sha_) << "round " << round << ": the source changed";
    EXPECT_TRUE(leftovers(*dir_).empty()) << "round " << round;
  }
  std::string log;
  EXPECT_EQ(test::run(kCli + " inspect --check " + (*dir_ / "shared").string(), &log), 0) << log;
}

TEST_F(Faults, NoWaitSaysWhoHoldsTheLock) {
  std::string log;
  ASSERT_EQ(build("b.toml", "held", &log), 0) << log;
  const int fd = ::open((*dir_ / ".held.r3dm-lock").c_str(), O_RDWR);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX), 0);
  EXPECT_EQ(test::run("cd '" + dir_->string() + "' && " + kCli +
                          " build -q --no-wait b.toml --dataset src --out held",
                      &log),
            3);
  EXPECT_NE(log.find("is building it now"), std::string::npos) << log;
  ::close(fd);
}

TEST_F(Faults, FullDisk) {
  const fs::path mnt = *dir_ / "small_disk";
  fs::create_directories(mnt);
  std::string log;
  if (test::run("mount -t tmpfs -o size=160k tmpfs '" + mnt.string() + "'", &log) != 0)
    GTEST_SKIP() << "cannot mount a tmpfs here: " << log;
  // Across filesystems every file is copied: the disk fills while the build writes.
  const int rc = build("b.toml", mnt.string() + "/out", &log);
  test::run("umount '" + mnt.string() + "'");
  EXPECT_EQ(rc, 3) << log;
  EXPECT_NE(log.find("no space left on device"), std::string::npos) << log;
}

// A tile of the source with an index out of range, then one with garbage bytes, then one cut
// short: plan and build fail naming the file, and nothing is published.
TEST_F(Faults, CorruptSourceTilesAreErrors) {
  const fs::path bad = *dir_ / "bad";
  fs::remove_all(bad);
  fs::copy(*dir_ / "src", bad, fs::copy_options::recursive);
  const std::string rel = "14/4194/map_14_4194_50586.osgb";  // holds the pad's leaves
  const std::string original = test::read_tree(*dir_ / "src").at(rel);
  auto cases = std::vector<std::pair<std::string, std::string>>{};
  {
    osg::ref_ptr<osg::Node> n = osgDB::readRefNodeFile((*dir_ / "src" / rel).string());
    ASSERT_TRUE(n);
    for (osg::MatrixTransform* t : find_transforms_all(n.get()))
      if (t->getName() == "map_15_8389_101173") {
        auto* g = t->getChild(0)->asGeode()->getDrawable(0)->asGeometry();
        auto* de = dynamic_cast<osg::DrawElementsUInt*>(g->getPrimitiveSet(0));
        ASSERT_TRUE(de);
        (*de)[4] = 999999;
      }
    auto bytes = serialize_node(*n, "osgb");
    ASSERT_TRUE(bytes.ok());
    cases.push_back({"index out of range", *bytes});
  }
  std::string flipped = original;
  for (size_t i = 16; i < 80 && i < flipped.size(); ++i) flipped[i] = char(~flipped[i]);
  cases.push_back({"flipped header bits", flipped});
  cases.push_back({"truncated", original.substr(0, original.size() / 2)});
  cases.push_back({"zero-filled", std::string(original.size(), '\0')});
  for (const auto& [what, bytes] : cases) {
    fs::remove(bad / rel);
    std::ofstream(bad / rel, std::ios::binary) << bytes;
    std::string log;
    const std::string cmd = "cd '" + dir_->string() + "' && timeout 20 " + kCli;
    EXPECT_EQ(test::run(cmd + " plan c.toml --dataset bad", &log), 1) << what << ": " << log;
    EXPECT_NE(log.find("map_14_4194_50586.osgb"), std::string::npos) << what << ": " << log;
    fs::remove_all(*dir_ / "badout");
    EXPECT_EQ(test::run(cmd + " build -q b.toml --dataset bad --out badout", &log), 1)
        << what << ": " << log;
    EXPECT_FALSE(fs::exists(*dir_ / "badout")) << what;
  }
  // A descriptor of an edited tile gone: an error naming it, not "partly outside".
  fs::remove(bad / rel);
  std::ofstream(bad / rel, std::ios::binary) << original;
  fs::remove(bad / "14/4194/map_14_4194_50586.xml");
  std::string log;
  EXPECT_EQ(
      test::run("cd '" + dir_->string() + "' && " + kCli + " plan c.toml --dataset bad", &log), 1)
      << log;
  EXPECT_NE(log.find("map_14_4194_50586.xml"), std::string::npos) << log;
  EXPECT_EQ(log.find("partly outside"), std::string::npos) << log;
}

}  // namespace
}  // namespace r3dm
