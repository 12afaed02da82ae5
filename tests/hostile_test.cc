// The hostile corpus (tests/hostile/, issue 11): manifests, GeoJSON and models that try to
// crash, hang, escape the manifest's folder or slip garbage into an output. Every case in
// tests/hostile/cases.txt runs through the r3dm-edit binary (with a time limit) in a copy of
// the corpus; its exit status and first message line must match tests/hostile/expected/, it
// must not crash or hang, a failed build must publish nothing, and nothing may appear in
// outside/ (the folder beside the manifests' folder that every escape aims at).
// Regenerate with R3DM_UPDATE_GOLDEN=1 and review the diff before committing.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <atomic>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include "runtime/synth/synth.h"
#include "tests/test_util.h"

namespace r3dm {
namespace {

namespace fs = std::filesystem;

using test::slurp;

// The first line r3dm-edit wrote about the case: OSG plugins print their own warnings to
// stderr before it ("Error reading file ..."), so lines with "error: ", "warning: " or ": ok ("
// come first; otherwise the first line.
std::string first_message(const std::string& s) {
  std::istringstream in(s);
  for (std::string l; std::getline(in, l);)
    if (l.find("error: ") != std::string::npos || l.find("warning: ") != std::string::npos ||
        l.find(": ok (") != std::string::npos)
      return l;
  return s.substr(0, s.find('\n'));
}

void replace_all(std::string& s, const std::string& from, const std::string& to) {
  if (from.empty()) return;
  for (size_t at = 0; (at = s.find(from, at)) != std::string::npos; at += to.size())
    s.replace(at, from.size(), to);
}

std::set<std::string> listing(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir, fs::directory_options::none))
    out.insert(e.path().lexically_relative(dir).string());
  return out;
}

struct Case {
  std::string command, manifest;
  std::vector<std::string> env;    // NAME=VALUE
  std::vector<std::string> flags;  // --allow-outside-paths ...
  std::string golden() const {
    std::string n = manifest;
    for (char& c : n)
      if (c == '/') c = '_';
    for (const std::string& f : flags) n += "_" + f.substr(2);
    return n + "." + command;
  }
};

TEST(HostileCorpus, EveryCaseFailsCleanlyWithItsGoldenMessage) {
  const fs::path src = fs::path(R3DM_SOURCE_DIR) / "tests/hostile";
  const fs::path tmp = fs::weakly_canonical(test::temp_dir("hostile"));
  for (const char* d : {"cases", "outside"})
    fs::copy(src / d, tmp / d, fs::copy_options::recursive | fs::copy_options::copy_symlinks);
  SynthOptions o = test::small_options(tmp / "ds");
  ASSERT_TRUE(synth(o).ok());
  fs::create_directories(tmp / "out");
  std::vector<Case> cases;
  std::istringstream lines(slurp(src / "cases.txt"));
  for (std::string line; std::getline(lines, line);) {
    std::istringstream w(line);
    std::string word;
    std::vector<std::string> words;
    while (w >> word) words.push_back(word);
    if (words.empty() || words[0][0] == '#') continue;
    if (words[0] == "mkfifo") {
      ASSERT_EQ(::mkfifo((tmp / "cases" / words.at(1)).c_str(), 0600), 0) << line;
      continue;
    }
    ASSERT_GE(words.size(), 2u) << line;
    Case c{words[0], words[1], {}, {}};
    for (size_t i = 2; i < words.size(); ++i)
      (words[i].rfind("--", 0) == 0 ? c.flags : c.env).push_back(words[i]);
    cases.push_back(c);
  }
  const std::set<std::string> outside_before = listing(tmp / "outside");
  // Run the cases four at a time (each with its own output files), then compare in order.
  fs::create_directories(tmp / "logs");
  std::vector<int> status(cases.size(), -1);
  std::atomic<size_t> next{0};
  auto worker = [&] {
    for (size_t i; (i = next++) < cases.size();) {
      const Case& c = cases[i];
      std::string cmd = "cd '" + (tmp / "cases").string() + "' && env";
      for (const std::string& e : c.env) cmd += " " + e;
      cmd += " timeout 120 " + std::string(R3DM_CLI) + " " + c.command + " '" + c.manifest + "'";
      for (const std::string& f : c.flags) cmd += " " + f;
      if (c.command == "plan" || c.command == "build") cmd += " --dataset ../ds";
      if (c.command == "build") cmd += " --out '" + (tmp / "out" / c.golden()).string() + "'";
      const fs::path log = tmp / "logs" / c.golden();
      cmd += " >'" + log.string() + ".out' 2>'" + log.string() + ".err'";
      status[i] = std::system(cmd.c_str());
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < 4; ++t) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  size_t checked = 0;
  for (size_t i = 0; i < cases.size(); ++i) {
    const Case& c = cases[i];
    const fs::path out = tmp / "out" / c.golden();
    const fs::path log = tmp / "logs" / c.golden();
    const int st = status[i];
    const int rc = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    const std::string msg_all = slurp(log.string() + ".err") + slurp(log.string() + ".out");
    std::string msg = first_message(msg_all);
    replace_all(msg, tmp.string(), "$TMP");
    const std::string got = "exit " + std::to_string(rc) + "\n" + msg + "\n";
    const fs::path golden = src / "expected" / (c.golden() + ".txt");
    test::expect_golden(golden, got, c.command + " " + c.manifest);
    EXPECT_NE(rc, 124) << c.manifest << " hung";
    EXPECT_LT(rc, 4) << c.manifest << " crashed";
    if (c.command == "build" && rc != 0) {
      EXPECT_FALSE(fs::exists(out)) << c.manifest << " published a broken output";
    }
    ++checked;
  }
  EXPECT_EQ(listing(tmp / "outside"), outside_before)
      << "something was written outside the manifest's folder";
  EXPECT_GE(checked, 150u);
}

}  // namespace
}  // namespace r3dm
