#include "runtime/exec/hash_cache.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fstream>
#include <thread>

#include "runtime/sha256.h"
#include "tests/test_util.h"

namespace r3dm::exec {
namespace {

namespace fs = std::filesystem;

void put(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary) << bytes;
}

// Makes `p` older than any timestamp the cache takes from now on (the racy rule would refuse it).
void age(const fs::path& p, int seconds) {
  struct stat st {};
  ASSERT_EQ(::stat(p.c_str(), &st), 0);
  struct timespec t[2] = {st.st_atim, st.st_mtim};
  t[0].tv_sec -= seconds, t[1].tv_sec -= seconds;
  ASSERT_EQ(::utimensat(AT_FDCWD, p.c_str(), t, 0), 0);
}

// The parent folder's mtime moves on, as a build's staging folder creation does.
void touch_folder(const fs::path& dir) {
  fs::create_directory(dir / "x");
  fs::remove(dir / "x");
}

TEST(HashCache, TextRoundTripAndMalformedLinesSkipped) {
  std::map<StatKey, std::string> e;
  e[StatKey{1, 2, 3, 4, 5}] = std::string(64, 'a');
  e[StatKey{9, 8, 7, -6, 5}] = std::string(64, '0');
  const std::string t = hash_cache_text(e);
  EXPECT_EQ(parse_hash_cache(t), e);
  const std::string sha = std::string(64, 'b');
  const std::string hostile = t + "1 2 3 4\n" + "1 2 3 4 6 " + sha + " extra\n" + "1 2 3 4 7 " +
                              std::string(63, 'c') + "\n" + "1 2 3 4 8 " + std::string(64, 'G') +
                              "\n" + "x 2 3 4 9 " + sha + "\n" + std::string(5000, '9') + "\n" +
                              "1 2 3 4 10 " + sha + "\n";
  auto p = parse_hash_cache(hostile);
  EXPECT_EQ(p.size(), 3u);  // the two good ones, and the last line
  EXPECT_EQ(p[(StatKey{1, 2, 3, 4, 10})], sha);
  EXPECT_TRUE(parse_hash_cache("r3dm-edit hash cache 2\n1 2 3 4 5 " + sha + "\n").empty());
  EXPECT_TRUE(parse_hash_cache(std::string("\0\1\2", 3)).empty());
}

TEST(HashCache, HitsOnlyForTheSameKeyAndNeverForRacyFiles) {
  const fs::path dir = test::temp_dir("hash-cache");
  const fs::path out = dir / "out", f = dir / "f.bin", fresh = dir / "fresh.bin";
  put(f, "first bytes");
  age(f, 10);
  {
    touch_folder(dir);
    HashCache c(out);
    c.load(true);
    EXPECT_EQ(c.sha(f), sha256_hex("first bytes"));
    put(fresh, "written just now");  // racy: its mtime is not older than the folder's
    EXPECT_EQ(c.sha(fresh), sha256_hex("written just now"));
    EXPECT_EQ(c.misses(), 2u);
    c.save();
  }
  EXPECT_TRUE(fs::exists(dir / ".out.r3dm-hashes"));
  {
    touch_folder(dir);
    HashCache c(out);
    c.load(true);
    EXPECT_EQ(c.sha(f), sha256_hex("first bytes"));
    EXPECT_EQ(c.hits(), 1u);
    EXPECT_EQ(c.sha(fresh), sha256_hex("written just now"));
    EXPECT_EQ(c.misses(), 1u) << "a racy file was trusted";
    c.save();
  }
  // Same size, mtime put back: only ctime tells, and the cache must read the file again.
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  struct stat before {};
  ASSERT_EQ(::stat(f.c_str(), &before), 0);
  put(f, "other bytes");
  struct timespec t[2] = {before.st_atim, before.st_mtim};
  ASSERT_EQ(::utimensat(AT_FDCWD, f.c_str(), t, 0), 0);
  touch_folder(dir);
  HashCache c(out);
  c.load(true);
  EXPECT_EQ(c.sha(f), sha256_hex("other bytes"));
  EXPECT_EQ(c.hits(), 0u);
  // A cache read with load(false) (--clean) trusts nothing.
  HashCache clean(out);
  clean.load(false);
  clean.sha(f);
  EXPECT_EQ(clean.hits(), 0u);
}

TEST(HashCache, ACorruptCacheIsAnEmptyOne) {
  const fs::path dir = test::temp_dir("hash-cache-corrupt");
  const fs::path f = dir / "f.bin";
  put(f, "bytes");
  put(dir / ".out.r3dm-hashes", "r3dm-edit hash cache 1\n\xff\xfe garbage\n1 2\n");
  HashCache c(dir / "out");
  c.load(true);
  EXPECT_EQ(c.sha(f), sha256_hex("bytes"));
  EXPECT_EQ(c.sha(dir / "missing"), "");
  EXPECT_EQ(c.sha(dir), "") << "a folder is not hashed";
}

}  // namespace
}  // namespace r3dm::exec
