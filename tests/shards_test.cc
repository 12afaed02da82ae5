// Sharded builds: N shards built as parallel processes and merged equal a single-process build
// byte for byte (N = 3, 4 and 6 on the 4-root demo dataset: some shards then build nothing);
// merge refuses shards that do not cover one plan exactly.
#include <gtest/gtest.h>

#include <filesystem>

#include "tests/test_util.h"

namespace r3dm {
namespace {

namespace fs = std::filesystem;

const std::string kCli = R3DM_CLI;
const std::string kAirfield = std::string(R3DM_SOURCE_DIR) + "/edits/airfield.toml";

class Shards : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(test::temp_dir("shards"));
    std::string log;
    ASSERT_EQ(run("synth -q -j 2 --out src", &log), 0) << log;
    ASSERT_EQ(run("build -q " + kAirfield + " --dataset src --out single", &log), 0) << log;
  }
  static void TearDownTestSuite() { delete dir_; }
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
  static fs::path* dir_;
};
fs::path* Shards::dir_ = nullptr;

TEST_F(Shards, MergedShardsEqualOneBuild) {
  const auto single = test::read_tree(*dir_ / "single");
  for (int n : {3, 4, 6}) {
    const std::string prefix = "n" + std::to_string(n) + "-";
    build_shards(n, prefix);
    std::string log;
    ASSERT_EQ(run("merge" + list(n, prefix) + " --out merged" + std::to_string(n), &log), 0) << log;
    EXPECT_TRUE(test::read_tree(*dir_ / ("merged" + std::to_string(n))) == single)
        << n << " shards differ from one build";
    EXPECT_EQ(run("inspect --check merged" + std::to_string(n), &log), 0) << log;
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

}  // namespace
}  // namespace r3dm
