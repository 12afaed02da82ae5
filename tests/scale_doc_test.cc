// docs/workflows/scale.md's recipes run as written: the Slurm job array script and its merge
// submission (with a stand-in `sbatch` that runs the array at once and `--wrap` with sh, as Slurm
// does), the local run of that script, and the Kubernetes Indexed Job's container command, each
// with the scheduler's index variable set by hand; the only change is the shared folder's path.
// Each merged result equals a single build.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/test_util.h"

namespace r3dm {
namespace {

namespace fs = std::filesystem;

std::string page() {
  std::ifstream f(std::string(R3DM_SOURCE_DIR) + "/docs/workflows/scale.md");
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// The body of the first ``` block after `after` whose text starts with `start`.
std::string block(const std::string& text, const std::string& after, const std::string& start) {
  size_t at = text.find(after);
  while (at != std::string::npos) {
    at = text.find("```", at);
    if (at == std::string::npos) break;
    const size_t body = text.find('\n', at) + 1, end = text.find("```", body);
    if (text.compare(body, start.size(), start) == 0) return text.substr(body, end - body);
    at = end + 3;
  }
  return "";
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
    s.replace(at, from.size(), to);
  return s;
}

// The YAML folded scalar after "- >-": its lines joined by spaces.
std::string container_command(const std::string& yaml) {
  std::istringstream in(yaml.substr(yaml.find("- >-") + 4));
  std::string line, cmd;
  std::getline(in, line);
  while (std::getline(in, line) && line.find("volumeMounts") == std::string::npos)
    cmd += (cmd.empty() ? "" : " ") + line.substr(line.find_first_not_of(' '));
  return cmd;
}

class ScaleDoc : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(test::temp_dir("scale-doc"));
    ASSERT_TRUE(synth(test::small_options(*dir_ / "city")).ok());
    fs::create_directories(*dir_ / "edits");
    std::ofstream(*dir_ / "edits/city.toml") << test::kPadManifest << test::kDykeEdit;
    std::string log;
    ASSERT_EQ(sh(kCli + " build -q edits/city.toml --dataset city --out single", &log), 0) << log;
  }
  static void TearDownTestSuite() { delete dir_; }
  // Runs `script` with bash in the test folder, r3dm-edit on the PATH.
  static int sh(const std::string& script, std::string* log) {
    std::ofstream(*dir_ / "step.sh")
        << "set -e\nexport PATH='" << fs::path(kCli).parent_path().string() << "':\"$PATH\"\n"
        << script;
    return test::run("cd '" + dir_->string() + "' && bash step.sh", log);
  }
  static void expect_single(const std::string& out) {
    ASSERT_TRUE(fs::exists(*dir_ / out)) << out;
    EXPECT_TRUE(test::read_tree(*dir_ / out) == test::read_tree(*dir_ / "single")) << out;
  }
  static inline const std::string kCli = R3DM_CLI;
  static fs::path* dir_;
};
fs::path* ScaleDoc::dir_ = nullptr;

TEST_F(ScaleDoc, SlurmScriptAndItsMergeSubmission) {
  const std::string text = page();
  const std::string script = block(text, "### Slurm", "#!/bin/bash"),
                    submit = block(text, "then the merge", "jid=$(sbatch");
  ASSERT_NE(script, "");
  ASSERT_NE(submit, "");
  const std::string shared = dir_->string();
  std::ofstream(*dir_ / "build-city.sbatch") << replace_all(script, "/shared/r3dm", shared);
  // The stand-in: `sbatch --parsable SCRIPT` runs the array (1-8) at once and prints a job id;
  // `sbatch ... --wrap CMD` runs CMD with sh after it, as Slurm does.
  const std::string fake = R"(sbatch() {
  if [ "$1" = --parsable ]; then
    for i in $(seq 1 8); do SLURM_ARRAY_TASK_ID=$i bash "$2" || echo FAIL & done; wait; echo 17
    return
  fi
  while [ "$1" != --wrap ]; do shift; done
  sh -c "$2"
}
)";
  std::string log;
  ASSERT_EQ(sh(fake + replace_all(submit, "/shared/r3dm", shared), &log), 0) << log;
  EXPECT_EQ(log.find("FAIL"), std::string::npos) << log;
  expect_single("city-edited");
}

TEST_F(ScaleDoc, SlurmScriptRunLocally) {
  const std::string text = page();
  const std::string script = block(text, "### Slurm", "#!/bin/bash"),
                    local = block(text, "### Running the recipes locally", "export MANIFEST=");
  ASSERT_NE(local, "");
  std::ofstream(*dir_ / "build-city.sbatch") << script;
  // The page's own paths (the demo dataset, /tmp) replaced by this test's.
  const std::string run =
      "export MANIFEST=edits/city.toml DATASET=city PARTS=local-parts EDITED=local-edited\n" +
      local.substr(local.find('\n') + 1);
  std::string log;
  ASSERT_EQ(sh(run, &log), 0) << log;
  expect_single("local-edited");
}

TEST_F(ScaleDoc, KubernetesContainerCommand) {
  const std::string text = page();
  const std::string cmd = container_command(block(text, "### Kubernetes", "apiVersion:")),
                    merge = block(text, "run the merge as a second Job", "r3dm-edit merge");
  ASSERT_NE(cmd.find("JOB_COMPLETION_INDEX"), std::string::npos) << cmd;
  ASSERT_NE(merge, "");
  // The volume: a folder of its own, with the manifest and the dataset.
  const fs::path data = *dir_ / "k8s";
  fs::create_directories(data / "edits");
  fs::copy(*dir_ / "edits/city.toml", data / "edits/city.toml");
  fs::copy(*dir_ / "city", data / "city", fs::copy_options::recursive);
  std::string log;
  ASSERT_EQ(sh("for i in $(seq 0 7); do JOB_COMPLETION_INDEX=$i bash -c '" +
                   replace_all(cmd, "/data", data.string()) + "' || echo FAIL & done; wait\n" +
                   replace_all(merge, "/data", data.string()),
               &log),
            0)
      << log;
  EXPECT_EQ(log.find("FAIL"), std::string::npos) << log;
  expect_single("k8s/city-edited");
}

}  // namespace
}  // namespace r3dm
