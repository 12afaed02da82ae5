// Installing: `cmake --install` into a temporary prefix, the installed binary, its bash
// completion and man page, and the Debian package from `cpack -G DEB`.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/test_util.h"

namespace r3dm {
namespace {

namespace fs = std::filesystem;

const std::string kBuild = R3DM_BINARY_DIR;

std::string text_of(const fs::path& f) {
  std::ifstream in(f);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// What bash completes for the words of `line` (the last word being completed).
std::string complete(const fs::path& script, const std::string& line) {
  const std::string cmd =
      "bash -c 'source \"" + script.string() + "\"; COMP_WORDS=(" + line +
      "); COMP_CWORD=$((${#COMP_WORDS[@]} - 1)); _r3dm_edit; echo \"${COMPREPLY[*]}\"'";
  std::string out;
  EXPECT_EQ(test::run(cmd, &out), 0) << out;
  while (!out.empty() && out.back() == '\n') out.pop_back();
  return out;
}

TEST(Install, IntoATemporaryPrefixAndRun) {
  const fs::path prefix = test::temp_dir("install") / "usr";
  std::string out;
  ASSERT_EQ(test::run("cmake --install '" + kBuild + "' --prefix '" + prefix.string() + "'", &out),
            0)
      << out;
  const fs::path bin = prefix / "bin/r3dm-edit";
  ASSERT_TRUE(fs::is_regular_file(bin)) << out;
  ASSERT_EQ(test::run(bin.string() + " --version", &out), 0) << out;
  EXPECT_EQ(out.rfind("r3dm-edit 0.", 0), 0u) << out;
  const fs::path ds = prefix.parent_path() / "ds";
  ASSERT_EQ(test::run(bin.string() + " -q synth --out '" + ds.string() +
                          "' --levels 2 --extent 536832 6475008 536960 6475136",
                      &out),
            0)
      << out;
  EXPECT_EQ(out, "");
  EXPECT_EQ(test::run(bin.string() + " -q inspect --check '" + ds.string() + "'", &out), 0) << out;

  const fs::path completion = prefix / "share/bash-completion/completions/r3dm-edit";
  ASSERT_TRUE(fs::is_regular_file(completion));
  EXPECT_EQ(complete(completion, "r3dm-edit sy"), "synth");
  EXPECT_EQ(complete(completion, "r3dm-edit inspect x --js"), "--json");
  EXPECT_EQ(complete(completion, "r3dm-edit -q build --al"), "--allow-outside-paths");
  EXPECT_EQ(complete(completion, "r3dm-edit view --vie"), "--viewer");

  const fs::path man = prefix / "share/man/man1/r3dm-edit.1";
  ASSERT_TRUE(fs::is_regular_file(man))
      << "no man page: is help2man installed? (./dev installs it)";
  const std::string page = text_of(man);
  EXPECT_NE(page.find(".TH R3DM-EDIT \"1\""), std::string::npos) << page.substr(0, 300);
  EXPECT_NE(page.find("snapshot"), std::string::npos);
  EXPECT_NE(page.find("exit status"), std::string::npos);
}

TEST(Install, DebianPackageDeclaresItsRuntimeDependencies) {
  const fs::path dir = test::temp_dir("cpack");
  std::string out;
  ASSERT_EQ(test::run("cd '" + dir.string() + "' && cpack -G DEB --config '" + kBuild +
                          "/CPackConfig.cmake' -B '" + dir.string() + "'",
                      &out),
            0)
      << out;
  fs::path deb;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".deb") deb = e.path();
  ASSERT_FALSE(deb.empty()) << out;
  ASSERT_EQ(test::run("dpkg-deb -f '" + deb.string() + "' Package Depends", &out), 0) << out;
  EXPECT_NE(out.find("Package: r3dm-edit"), std::string::npos) << out;
  for (const char* lib : {"libopenscenegraph", "libgdal", "libproj", "libtinyxml2", "libtinygltf"})
    EXPECT_NE(out.find(lib), std::string::npos) << lib << " missing from: " << out;
  ASSERT_EQ(test::run("dpkg-deb -c '" + deb.string() + "'", &out), 0) << out;
  for (const char* f : {"./usr/bin/r3dm-edit", "./usr/share/bash-completion/completions/r3dm-edit",
                        "./usr/share/man/man1/r3dm-edit.1"})
    EXPECT_NE(out.find(f), std::string::npos) << f << " missing from: " << out;
}

}  // namespace
}  // namespace r3dm
