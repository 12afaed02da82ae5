// Golden diagnostics: every tests/manifests/invalid/<case> with its exact expected output in
// <case>.expected. Regenerate with R3DM_UPDATE_GOLDEN=1 and review the diff before committing.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "compiler/validate.h"
#include "tests/test_util.h"

namespace r3dm {
namespace {

namespace fs = std::filesystem;

TEST(GoldenDiagnostics, InvalidManifests) {
  const fs::path dir = fs::path(R3DM_SOURCE_DIR) / "tests/manifests/invalid";
  const fs::path old = fs::current_path();
  fs::current_path(dir);  // diagnostics print paths as given: keep them short and stable
  size_t cases = 0;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string ext = e.path().extension().string();
    if (ext == ".toml" || ext == ".xml" || ext == ".yaml") files.push_back(e.path().filename());
  }
  std::sort(files.begin(), files.end());
  for (const fs::path& f : files) {
    Diagnostics d;
    Manifest m;
    load_manifest(f.string(), ValidateOptions{}, d, m);
    const std::string got = d.render();
    EXPECT_FALSE(d.all().empty()) << f << " produced no diagnostic";
    const fs::path expected = f.string() + ".expected";
    test::expect_golden(expected, got, "diagnostics of " + f.string());
    ++cases;
  }
  fs::current_path(old);
  EXPECT_GE(cases, 30u);
}

}  // namespace
}  // namespace r3dm
