// Every example manifest built on the procedural demo dataset and judged as a viewer sees it:
// paged through OSG's DatabasePager from another working folder, edits reaching every level, no
// path of the checkout or the build folder inside any output file, the source untouched, and
// the TOML and XML spellings of one example giving the same tiles.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "runtime/pager_check.h"
#include "runtime/sha256.h"
#include "tests/test_util.h"

namespace r3dm {
namespace {

namespace fs = std::filesystem;

const std::string kCli = R3DM_CLI;
const fs::path kEdits = fs::path(R3DM_SOURCE_DIR) / "edits";

std::map<std::string, std::string> tiles_of(const fs::path& out) {
  auto t = test::read_tree(out);
  t.erase("r3dm-edit.lock");  // names the manifest file
  t.erase("r3dm-edit.explain.json");
  return t;
}

TEST(ExampleBuilds, EveryExamplePagesAtEveryLevel) {
  const fs::path dir = test::temp_dir("examples");
  std::string log;
  ASSERT_EQ(test::run(kCli + " synth -q -j 2 --out " + (dir / "dataset").string(), &log), 0) << log;
  const auto source = test::read_tree(dir / "dataset");
  std::map<std::string, std::map<std::string, std::string>> built;
  for (const auto& e : fs::directory_iterator(kEdits)) {
    const std::string ext = e.path().extension().string();
    if (ext != ".toml" && ext != ".xml") continue;
    const std::string name = e.path().filename().string();
    const fs::path out = dir / ("out-" + name);
    // From the root folder: nothing may depend on the working folder.
    ASSERT_EQ(test::run("cd / && " + kCli + " build " + e.path().string() + " --dataset " +
                            (dir / "dataset").string() + " --out " + out.string(),
                        &log),
              0)
        << name << ": " << log;
    // (no std::regex: GCC 12 warns inside it under -O2 with sanitizers, and -Werror is on)
    const size_t at = log.find("tiles rewritten per level:");
    ASSERT_NE(at, std::string::npos) << log;
    const std::string levels = log.substr(at, log.find(';', at) - at);
    for (int level = 12; level <= 15; ++level)
      EXPECT_NE(levels.find(" " + std::to_string(level) + ":"), std::string::npos)
          << name << ": nothing rewritten at level " << level;
    auto r = page_like_a_viewer(out);
    ASSERT_TRUE(r.ok()) << r.status().message();
    EXPECT_TRUE(r->ok()) << name << ": "
                         << (r->problems.empty() ? r->opened_outside.front() : r->problems.front());
    EXPECT_EQ(r->transforms.size(), 340u) << name;
    EXPECT_EQ(test::run("cd / && " + kCli + " inspect --check " + out.string(), &log), 0)
        << name << ": " << log;
    for (const auto& [path, bytes] : test::read_tree(out)) {
      EXPECT_EQ(bytes.find(R3DM_SOURCE_DIR), std::string::npos)
          << name << ": " << path << " names the checkout";
      EXPECT_EQ(bytes.find(dir.string()), std::string::npos)
          << name << ": " << path << " names the build folder";
    }
    built[name] = tiles_of(out);
  }
  EXPECT_GE(built.size(), 8u);
  for (const auto& [name, tiles] : built) {
    if (name.size() < 5 || name.substr(name.size() - 4) != ".xml") continue;
    const std::string twin = name.substr(0, name.size() - 4) + ".toml";
    if (built.count(twin)) {
      EXPECT_TRUE(tiles == built[twin]) << name << " and " << twin << " differ";
    }
  }
  EXPECT_TRUE(test::read_tree(dir / "dataset") == source) << "a build changed the source";
  // The bytes of every example's output, recorded: a refactoring must not change them (and a
  // change that should is reviewed as a diff of this file). R3DM_UPDATE_GOLDEN=1 rewrites it.
  std::string digests;
  for (const auto& [name, tiles] : built) {
    std::string all;
    for (const auto& [path, bytes] : tiles) all += path + " " + sha256_hex(bytes) + "\n";
    digests += name + " " + sha256_hex(all) + "\n";
  }
  test::expect_golden(fs::path(R3DM_SOURCE_DIR) / "tests/golden/example_outputs.txt", digests,
                      "example outputs");
}

}  // namespace
}  // namespace r3dm
