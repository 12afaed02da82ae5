// docs/workflows/review.md, run: every recipe marked "<!-- recipe: NAME -->" is taken from the page
// itself and exercised in a temporary git repository with two commits (textconv, pre-commit
// hook, GitHub Actions and GitLab CI jobs), so the page cannot drift from what works.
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

using test::slurp;

using test::spit;

// The fenced block after "<!-- recipe: NAME -->" in the page.
std::string recipe(const std::string& name) {
  const std::string page = slurp(fs::path(R3DM_SOURCE_DIR) / "docs/workflows/review.md");
  const size_t at = page.find("<!-- recipe: " + name + " -->");
  EXPECT_NE(at, std::string::npos) << name;
  if (at == std::string::npos) return "";
  const size_t open = page.find('\n', page.find("```", at)) + 1;
  return page.substr(open, page.find("```", open) - open);
}

// The r3dm-edit and mkdir lines of a CI job's script, as the runner would run them.
std::string job_commands(const std::string& yaml) {
  std::string out;
  std::istringstream in(yaml);
  for (std::string line; std::getline(in, line);) {
    size_t i = line.find_first_not_of(" -");
    if (i == std::string::npos) continue;
    line = line.substr(i);
    if (line.rfind("r3dm-edit ", 0) == 0 || line.rfind("mkdir ", 0) == 0) out += line + "\n";
  }
  return out;
}

class ReviewWorkflow : public ::testing::Test {
 protected:
  void SetUp() override {
    repo_ = test::temp_dir(
        "review-" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    ASSERT_TRUE(synth(test::small_options(repo_ / "data/dataset")).ok());
    ASSERT_EQ(sh("git init -q . && git config user.name t && git config user.email t@t"), 0);
    spit(repo_ / ".gitignore", "data/\nreview/\n");
    spit(repo_ / ".gitattributes", recipe("gitattributes"));
    ASSERT_EQ(sh(recipe("textconv")), 0);
    spit(repo_ / "edits/city.toml", std::string(test::kPadManifest) + test::kDykeEdit);
    ASSERT_EQ(sh("git add -A && git commit -q -m one"), 0);
  }
  // Commit 2: reformatted, commented, and the dyke raised by one metre more.
  void second_commit() {
    std::string m =
        "# raised after the flood study\n" + std::string(test::kPadManifest) + test::kDykeEdit;
    m.replace(m.find("dz = 2.5"), 8, "dz   = 3.5");
    spit(repo_ / "edits/city.toml", m);
    ASSERT_EQ(sh("git commit -q -a -m two"), 0);
  }
  int sh(const std::string& cmd, std::string* out = nullptr) {
    const std::string path = fs::path(kCli).parent_path().string();
    return test::run("cd '" + repo_.string() + "' && PATH='" + path + "':\"$PATH\" && " + cmd, out);
  }
  fs::path repo_;
};

TEST_F(ReviewWorkflow, GitDiffShowsOnlyTheChangedValue) {
  second_commit();
  std::string out;
  ASSERT_EQ(sh("git diff HEAD~1 HEAD -- edits/city.toml", &out), 0) << out;
  EXPECT_NE(out.find("\n-dz = 2.5\n"), std::string::npos) << out;
  EXPECT_NE(out.find("\n+dz = 3.5\n"), std::string::npos) << out;
  EXPECT_EQ(out.find("flood study"), std::string::npos) << out;  // a comment is no change
  size_t changed = 0;
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);)
    changed += (line[0] == '-' || line[0] == '+') && line.rfind("---", 0) && line.rfind("+++", 0);
  EXPECT_EQ(changed, 2u) << out;
  // Without the attribute git shows the text as it is.
  ASSERT_EQ(sh("git -c diff.r3dm.textconv=cat diff HEAD~1 HEAD -- edits/city.toml", &out), 0);
  EXPECT_NE(out.find("flood study"), std::string::npos);
}

TEST_F(ReviewWorkflow, PreCommitHookRefusesNonCanonicalOrInvalidManifests) {
  spit(repo_ / ".git/hooks/pre-commit", recipe("pre-commit"));
  fs::permissions(repo_ / ".git/hooks/pre-commit", fs::perms::owner_all, fs::perm_options::add);
  std::string out;
  // Not canonical (a key out of order): refused, and fmt says how to fix it.
  std::string m = std::string(test::kPadManifest);
  m.replace(0, m.find("\n[[edit]]"), "crs = \"EPSG:3006+5613\"\nschema_version = 1\n");
  spit(repo_ / "edits/city.toml", m);
  EXPECT_NE(sh("git commit -q -a -m bad 2>&1", &out), 0) << out;
  EXPECT_NE(out.find("not in canonical form"), std::string::npos) << out;
  // Canonical but invalid (a footprint that crosses itself): refused by validate.
  m = test::kPadManifest;
  const size_t poly = m.find("polygon = ");
  m.replace(
      poly, m.find('\n', poly) - poly,
      "polygon = [\n  [536870.0, 6475040.0],\n  [536930.0, 6475100.0],\n  [536930.0, 6475040.0],\n"
      "  [536870.0, 6475100.0],\n]");
  spit(repo_ / "edits/city.toml", m);
  EXPECT_NE(sh("git commit -q -a -m invalid 2>&1", &out), 0) << out;
  EXPECT_NE(out.find("edits/city.toml:11:11: error: polygon crosses itself"), std::string::npos)
      << out;
  EXPECT_EQ(sh("git log --oneline | wc -l | grep -qx 1"), 0);  // neither was committed
  // Canonical and valid (after fmt -i): committed; a non-manifest file is not checked.
  m = std::string(test::kPadManifest) + test::kDykeEdit;
  m.replace(m.find("dz = 2.5"), 8, "dz = 3.5");
  spit(repo_ / "edits/city.toml", m);
  ASSERT_EQ(sh("r3dm-edit fmt -i edits/city.toml"), 0);
  spit(repo_ / "notes.xml", "<not a manifest/>");
  spit(repo_ / ".gitattributes", recipe("gitattributes") + "notes.xml -diff\n");
  ASSERT_EQ(sh("git add -A && git commit -q -m good 2>&1", &out), 0) << out;
  EXPECT_EQ(sh("git show HEAD --stat | grep -q 'edits/city.toml'"), 0);
}

TEST_F(ReviewWorkflow, CiJobsWriteTheMarkdownReviewWithPictures) {
  second_commit();
  for (const char* ci : {"github", "gitlab"}) {
    const std::string yaml = recipe(ci);
    spit(repo_ / "ci.yml", yaml);
    std::string out;
    ASSERT_EQ(sh("python3 -c 'import sys, yaml; yaml.safe_load(open(\"ci.yml\"))'", &out), 0)
        << ci << out;
    const std::string commands = job_commands(yaml);
    ASSERT_NE(commands.find("--format markdown --images"), std::string::npos) << ci;
    fs::remove_all(repo_ / "review");
    const std::string base = std::string(ci) == "github"
                                 ? "BASE=HEAD~1"
                                 : "CI_MERGE_REQUEST_DIFF_BASE_SHA=$(git rev-parse HEAD~1)";
    ASSERT_EQ(sh("export " + base + " && " + commands, &out), 0) << ci << ": " << commands << out;
    const std::string md = slurp(repo_ / "review/review.md");
    EXPECT_NE(md.find("| ~ | `dyke` | offset | changed |"), std::string::npos) << md;
    EXPECT_NE(md.find("![dz](images/dyke-dz.png)"), std::string::npos)
        << md;  // relative to the report
    for (const char* f :
         {"dyke-before.png", "dyke-after.png", "dyke-dz.png", "dyke-dz.pgw", "dyke-dz.prj"})
      EXPECT_TRUE(fs::exists(repo_ / "review/images" / f)) << ci << " " << f;
    EXPECT_FALSE(fs::exists(repo_ / "review/images/pad-dz.png"));  // unchanged: no pictures
  }
}

}  // namespace
}  // namespace r3dm
