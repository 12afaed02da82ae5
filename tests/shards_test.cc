// Sharded builds: N shards built as parallel processes and merged equal a single-process build
// byte for byte, for N = 1..8 on the demo terrain with 16 root tiles (synth --levels 3) under
// edits spread over every root, and for N = 8 under the airfield (most shards build nothing);
// the largest share holds at most 1.3x the mean; merge refuses shards that do not cover one plan
// exactly.
#include "runtime/exec/shards.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "runtime/lock_file.h"
#include "tests/test_util.h"

namespace r3dm {
namespace {

namespace fs = std::filesystem;

const std::string kCli = R3DM_CLI;
const std::string kAirfield = std::string(R3DM_SOURCE_DIR) + "/edits/airfield.toml";

// One offset at the centre of the first leaf of k = 1 + (r mod 4) files of level 14 under root
// r: root subtrees of 2, 3, 4 and 5 files, which whole-subtree shares can balance for N = 1..8.
std::string spread_manifest() {
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(1);
  o << "schema_version = 1\ncrs = \"EPSG:3006+5613\"\n";
  for (int r = 0; r < 16; ++r)
    for (int c = 0; c < 1 + r % 4; ++c) {
      const double x = 536576 + 256 * (r % 4) + 128 * (c % 2) + 28,
                   y = 6474752 + 256 * (r / 4) + 128 * (c / 2) + 28;
      o << "\n[[edit]]\nid = \"r" << r << "c" << c << "\"\nkind = \"offset\"\ndz = 1.5\n\n"
        << "[edit.footprint]\npolygon = [[" << x << ", " << y << "], [" << x + 8 << ", " << y
        << "], [" << x + 8 << ", " << y + 8 << "], [" << x << ", " << y + 8 << "]]\n";
    }
  return o.str();
}

class Shards : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(test::temp_dir("shards"));
    std::string log;
    ASSERT_EQ(run("synth -q -j 2 --levels 3 --out src", &log), 0) << log;
    ASSERT_EQ(run("build -q " + kAirfield + " --dataset src --out single", &log), 0) << log;
    Diagnostics d;
    auto p = test::plan_manifest(*dir_ / "spread.toml", spread_manifest(), *dir_ / "src", d);
    ASSERT_TRUE(p) << d.render();
    spread_ = new Plan(*p);
  }
  static void TearDownTestSuite() {
    delete dir_;
    delete spread_;
  }
  static int run(const std::string& args, std::string* log) {
    return test::run("cd '" + dir_->string() + "' && " + kCli + " " + args, log);
  }
  // All N shards at once, as a job array would run them.
  static void build_shards(int n, const std::string& prefix,
                           const std::string& manifest = kAirfield) {
    std::string cmd = "cd '" + dir_->string() + "' && { ";
    for (int i = 1; i <= n; ++i)
      cmd += "( " + kCli + " build -q " + manifest + " --dataset src --out " + prefix +
             std::to_string(i) + " --shard " + std::to_string(i) + "/" + std::to_string(n) +
             " || echo FAIL ) & ";
    std::string log;
    test::run(cmd + "wait; }", &log);
    ASSERT_EQ(log.find("FAIL"), std::string::npos) << log;
  }
  static std::string list(int n, const std::string& prefix) {
    std::string s;
    for (int i = 1; i <= n; ++i) s += " " + prefix + std::to_string(i);
    return s;
  }
  // N shards of `manifest` merged equal the single build at `single`.
  static void expect_merge_equals(int n, const std::string& manifest, const std::string& single) {
    const std::string prefix = single + "-n" + std::to_string(n) + "-",
                      merged = single + "-merged" + std::to_string(n);
    build_shards(n, prefix, manifest);
    std::string log;
    ASSERT_EQ(run("merge" + list(n, prefix) + " --out " + merged, &log), 0) << log;
    EXPECT_TRUE(test::read_tree(*dir_ / merged) == test::read_tree(*dir_ / single))
        << n << " shards of " << manifest << " differ from one build";
    EXPECT_EQ(run("inspect --check " + merged, &log), 0) << log;
  }
  static fs::path* dir_;
  static Plan* spread_;
};
fs::path* Shards::dir_ = nullptr;
Plan* Shards::spread_ = nullptr;

TEST_F(Shards, OneToEightShardsEqualOneBuild) {
  ASSERT_EQ(spread_->info.roots.size(), 16u);
  std::string log;
  ASSERT_EQ(run("build -q spread.toml --dataset src --out spread-single", &log), 0) << log;
  for (int n = 1; n <= 8; ++n) expect_merge_equals(n, "spread.toml", "spread-single");
  expect_merge_equals(8, kAirfield, "single");
  // Each part holds exactly the files assign_shards gives it.
  const auto share = exec::assign_shards(*spread_, 5);
  for (int i = 1; i <= 5; ++i) {
    const fs::path part = *dir_ / ("spread-single-n5-" + std::to_string(i));
    auto lock = read_lock(part / "r3dm-edit.lock");
    ASSERT_TRUE(lock.ok()) << lock.status().message();
    for (const auto& [path, r] : lock->records) EXPECT_EQ(share.at(path), i - 1) << path;
    size_t mine = 0;
    for (const auto& [path, s] : share) mine += s == i - 1;
    EXPECT_EQ(lock->records.size(), mine) << "part " << i;
  }
}

// The largest share is within 1.3x the mean: the subtrees of 2..5 files allow it for every N up
// to 8 (a split in root order would not: 8, 12, 16 and 20 files for N = 4).
TEST_F(Shards, TheLargestShareIsWithinOnePointThreeOfTheMean) {
  for (int n = 1; n <= 8; ++n) {
    const auto share = exec::assign_shards(*spread_, n);
    std::vector<size_t> load(size_t(n), 0);
    for (const auto& [path, s] : share) ++load[size_t(s)];
    const double mean = double(spread_->files.size()) / n;
    const size_t most = *std::max_element(load.begin(), load.end());
    EXPECT_LE(double(most), 1.3 * mean) << n << " shards: " << most << " files vs mean " << mean;
  }
}

TEST_F(Shards, MergeRefusesAnIncompleteOrMixedSet) {
  build_shards(3, "a-");
  std::string log;
  EXPECT_EQ(run("merge a-1 a-2 --out bad", &log), 1) << log;
  EXPECT_NE(log.find("shard 3/3 is missing"), std::string::npos) << log;
  EXPECT_EQ(run("merge a-1 a-2 a-2 --out bad", &log), 1) << log;
  EXPECT_NE(log.find("given twice"), std::string::npos) << log;
  // A shard of another plan (another manifest).
  build_shards(3, "b-", std::string(R3DM_SOURCE_DIR) + "/edits/offset.toml");
  EXPECT_EQ(run("merge a-1 a-2 b-3 --out bad", &log), 1) << log;
  EXPECT_NE(log.find("another plan"), std::string::npos) << log;
  EXPECT_EQ(run("merge single --out bad", &log), 1) << log;
  EXPECT_NE(log.find("not a shard"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(*dir_ / "bad"));
  EXPECT_EQ(run("build -q " + kAirfield + " --dataset src --out x --shard 4/3", &log), 2) << log;
}

// Shards live on shared file systems for a while: merge publishes only what their lock files
// recorded, never into a dataset or over a shard.
TEST_F(Shards, MergeRefusesTamperedShardsAndOutsideOuts) {
  build_shards(2, "t-");
  std::string log;
  auto lock = read_lock(*dir_ / "t-1" / "r3dm-edit.lock");
  ASSERT_TRUE(lock.ok() && !lock->records.empty());
  const std::string built = lock->records.begin()->first;
  auto expect_refused = [&](const std::string& args, const std::string& why) {
    EXPECT_EQ(run("merge t-1 t-2 " + args, &log), 1) << log;
    EXPECT_NE(log.find(why), std::string::npos) << log;
  };
  expect_refused("--out src/inside", "the output must not be inside a dataset");
  EXPECT_FALSE(fs::exists(*dir_ / "src" / "inside"));
  expect_refused("--out t-2", "the output must not be a shard");
  // The parts' source, itself an earlier build's output (so a folder merge may replace).
  ASSERT_EQ(run("build -q " + kAirfield + " --dataset src --out src-out", &log), 0) << log;
  for (int i = 1; i <= 2; ++i)
    ASSERT_EQ(run("build -q " + kAirfield + " --dataset src-out --out u-" + std::to_string(i) +
                      " --shard " + std::to_string(i) + "/2",
                  &log),
              0)
        << log;
  EXPECT_EQ(run("merge u-1 u-2 --out src-out", &log), 1) << log;
  EXPECT_NE(log.find("the shards' source dataset"), std::string::npos) << log;
  EXPECT_TRUE(fs::exists(*dir_ / "src-out" / "dataset.xml"));
  expect_refused("--out t-2/x", "the output must not be a shard");
  EXPECT_TRUE(fs::exists(*dir_ / "t-2" / "r3dm-edit.lock"));
  // A built file changed (a new file: the parts' other files are links into the source).
  auto replace = [&](const fs::path& f, const std::string& bytes) {
    fs::remove(f);
    std::ofstream(f, std::ios::binary) << bytes;
  };
  const std::string original = test::read_tree(*dir_ / "t-1").at(built);
  replace(*dir_ / "t-1" / built, original + "x");
  expect_refused("--out m", "changed since its shard was built");
  replace(*dir_ / "t-1" / built, original);
  const std::string xml = test::read_tree(*dir_ / "t-2").at("dataset.xml");
  replace(*dir_ / "t-2" / "dataset.xml", xml + " ");
  expect_refused("--out m", "changed since its shard was built");
  replace(*dir_ / "t-2" / "dataset.xml", xml);
  // A file in one part only, and an untouched file that differs between the parts.
  std::ofstream(*dir_ / "t-2" / "extra.txt") << "x";
  expect_refused("--out m", "in this shard only");
  fs::remove(*dir_ / "t-2" / "extra.txt");
  EXPECT_FALSE(fs::exists(*dir_ / "m"));
  EXPECT_EQ(run("merge t-1 t-2 --out m", &log), 0) << log;
  EXPECT_TRUE(test::read_tree(*dir_ / "m") == test::read_tree(*dir_ / "single"));
  // Merged again into the same OUT (a job array's second run, a merge after a crash): the
  // previous output is replaced, not taken for the source.
  EXPECT_EQ(run("merge t-1 t-2 --out m", &log), 0) << log;
  EXPECT_TRUE(test::read_tree(*dir_ / "m") == test::read_tree(*dir_ / "single"));
  // A part without its explanation would publish an explanation of part of the build.
  fs::rename(*dir_ / "t-2" / "r3dm-edit.explain.json", *dir_ / "t-2.explain");
  expect_refused("--out m2", "r3dm-edit.explain.json: missing or unreadable");
  fs::rename(*dir_ / "t-2.explain", *dir_ / "t-2" / "r3dm-edit.explain.json");
  EXPECT_FALSE(fs::exists(*dir_ / "m2"));
}

// Parts built from two versions of the source (a tile replaced between two shards' builds, by a
// new file as a dataset update does) make what no single build makes: refused. (An edit that
// propagates from the finest tiles records them by one hash in every part it reaches.)
TEST_F(Shards, MergeRefusesPartsOfTwoSourceVersions) {
  std::string log;
  test::spit(*dir_ / "pad.toml",
             "schema_version = 1\ncrs = \"EPSG:3006+5613\"\n\n[[edit]]\nid = \"pad\"\nkind = "
             "\"flatten\"\nheight = 70.0\nblend = 10.0\npropagate = \"raycast\"\n\n"
             "[edit.footprint]\npolygon = [[536800.0, 6474980.0], [536870.0, 6474980.0], "
             "[536870.0, 6475040.0], [536800.0, 6475040.0]]\n");
  fs::remove_all(*dir_ / "v-src");
  fs::copy(*dir_ / "src", *dir_ / "v-src", fs::copy_options::recursive);
  for (int i : {1, 2})
    ASSERT_EQ(run("build -q pad.toml --dataset v-src --out v-" + std::to_string(i) + " --shard " +
                      std::to_string(i) + "/4",
                  &log),
              0)
        << log;
  // A finest tile under the pad, updated in the source before shards 3 and 4 are built.
  const fs::path f = *dir_ / "v-src" / "14/4194/map_14_4194_50586.osgb";
  ASSERT_TRUE(fs::exists(f));
  const std::string bytes = test::slurp(f);
  fs::remove(f);
  test::spit(f, bytes + "x");
  for (int i : {3, 4})
    ASSERT_EQ(run("build -q pad.toml --dataset v-src --out v-" + std::to_string(i) + " --shard " +
                      std::to_string(i) + "/4",
                  &log),
              0)
        << log;
  EXPECT_EQ(run("merge v-1 v-2 v-3 v-4 --out v-m", &log), 1) << log;
  EXPECT_NE(log.find("were built from two versions of the source"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(*dir_ / "v-m"));
}

}  // namespace
}  // namespace r3dm
