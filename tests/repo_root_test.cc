// A clean clone's root holds only the project's own folders and files: no litter such as the
// map_*.png.attr files an extract once wrote into the working folder and that got committed.
#include <gtest/gtest.h>

#include <set>
#include <sstream>

#include "tests/test_util.h"

namespace r3dm {
namespace {

TEST(RepoRoot, HoldsOnlyWhatItShould) {
  const std::string src = R3DM_SOURCE_DIR;
  std::string out;
  // The index is what the next commit, and so a clean clone of it, holds.
  if (test::run("git -C '" + src + "' rev-parse --is-inside-work-tree", &out) != 0)
    GTEST_SKIP() << "not a git checkout";
  ASSERT_EQ(test::run("git -C '" + src + "' ls-files --cached", &out), 0) << out;
  const std::set<std::string> allowed = {".ci",        ".clang-format",  ".editorconfig",
                                         ".gitignore", "CMakeLists.txt", "CONTRIBUTING.md",
                                         "README.md",  "bench",          "cli",
                                         "cmake",      "compiler",       "dev",
                                         "docs",       "edits",          "runtime",
                                         "schemas",    "tests"};
  std::istringstream lines(out);
  std::set<std::string> seen;
  for (std::string line; std::getline(lines, line);) {
    if (line.empty()) continue;
    const std::string top = line.substr(0, line.find('/'));
    seen.insert(top);
    EXPECT_TRUE(allowed.count(top)) << "unexpected file at the repository root: " << line;
  }
  for (const char* must :
       {"CMakeLists.txt", "README.md", "cli", "compiler", "runtime", "tests", "dev"})
    EXPECT_TRUE(seen.count(must)) << must;
}

}  // namespace
}  // namespace r3dm
