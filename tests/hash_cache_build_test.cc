// The hash cache of incremental builds (runtime/exec/hash_cache.h) seen from a build: it lives
// beside OUT, never in it; it saves reading unchanged files; and a file changed behind its back
// (same size, mtime put back), or a corrupt cache, still gives a clean build's bytes.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>
#include <thread>

#include "runtime/executor.h"
#include "tests/test_util.h"

namespace r3dm {
namespace {

namespace fs = std::filesystem;

std::map<std::string, std::string> result_of(const fs::path& out) {
  auto t = test::read_tree(out);
  t.erase("r3dm-edit.explain.json");  // the one file that says how it was built
  return t;
}

Result<BuildSummary> build_into(const Plan& p, const fs::path& out, bool clean = false) {
  BuildOptions o;
  o.out = out;
  o.clean = clean;
  return build(p, o);
}

// Other bytes of the same length in place (same inode), and the mtime it had before.
void overwrite_keeping_mtime(const fs::path& f) {
  struct stat st {};
  ASSERT_EQ(::stat(f.c_str(), &st), 0);
  ASSERT_EQ(st.st_nlink, 1u) << f << " is linked (into the source?): not written in place";
  std::string bytes = test::read_tree(f.parent_path()).at(f.filename().string());
  for (char& c : bytes) c = char(c ^ 0x5a);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));  // a later ctime tick
  std::ofstream(f, std::ios::binary | std::ios::in | std::ios::out) << bytes;
  struct timespec t[2] = {st.st_atim, st.st_mtim};
  ASSERT_EQ(::utimensat(AT_FDCWD, f.c_str(), t, 0), 0);
}

class HashCacheBuild : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::temp_dir("hash-cache-build");
    ASSERT_TRUE(synth(test::small_options(dir_ / "src")).ok());
    Diagnostics d;
    auto p = test::plan_manifest(dir_ / "a.toml", std::string(test::kPadManifest) + test::kDykeEdit,
                                 dir_ / "src", d);
    ASSERT_TRUE(p) << d.render();
    plan_ = *p;
    ASSERT_TRUE(build_into(plan_, dir_ / "clean", true).ok());
    ASSERT_TRUE(build_into(plan_, dir_ / "out").ok());
    ASSERT_EQ(result_of(dir_ / "out"), result_of(dir_ / "clean"));
  }
  fs::path dir_;
  Plan plan_;
};

TEST_F(HashCacheBuild, LivesBesideOutAndOutEqualsACleanBuild) {
  EXPECT_TRUE(fs::is_regular_file(dir_ / ".out.r3dm-hashes"));
  auto again = build_into(plan_, dir_ / "out");
  ASSERT_TRUE(again.ok()) << again.status().message();
  EXPECT_EQ(again->files_rewritten, 0u);
  EXPECT_EQ(test::read_tree(dir_ / "out").count(".out.r3dm-hashes"), 0u);
  EXPECT_EQ(result_of(dir_ / "out"), result_of(dir_ / "clean"));
}

TEST_F(HashCacheBuild, AnOutputChangedBehindItsBackIsRebuilt) {
  const fs::path f = dir_ / "out" / plan_.files[0].path;
  overwrite_keeping_mtime(f);
  ASSERT_NE(result_of(dir_ / "out"), result_of(dir_ / "clean"));
  auto r = build_into(plan_, dir_ / "out");
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_GE(r->files_rewritten, 1u) << "the changed file was kept";
  EXPECT_EQ(result_of(dir_ / "out"), result_of(dir_ / "clean"));
}

TEST_F(HashCacheBuild, ACorruptOrHostileCacheIsIgnored) {
  // A hostile cache claims every hash for keys no file has; garbage around it.
  std::string text = "r3dm-edit hash cache 1\n";
  for (int i = 0; i < 100; ++i)
    text += std::to_string(i) + " " + std::to_string(i) + " 1 1 1 " + std::string(64, 'e') + "\n";
  text += std::string(1000, '\xff') + "\n";
  { std::ofstream(dir_ / ".out.r3dm-hashes", std::ios::binary | std::ios::trunc) << text; }
  overwrite_keeping_mtime(dir_ / "out" / plan_.files.back().path);
  auto r = build_into(plan_, dir_ / "out");
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ(result_of(dir_ / "out"), result_of(dir_ / "clean"));
}

}  // namespace
}  // namespace r3dm
