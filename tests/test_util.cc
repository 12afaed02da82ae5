#include "tests/test_util.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "compiler/resolve.h"
#include "compiler/validate.h"
#include "runtime/exec/tile_work.h"
#include "runtime/sha256.h"
#include "runtime/tile_key.h"

namespace r3dm::test {

namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("r3dm-test-" + std::to_string(getpid())) / name;
  fs::remove_all(p);
  fs::create_directories(p);
  static struct Cleanup {
    ~Cleanup() {
      std::error_code ec;
      fs::remove_all(fs::temp_directory_path() / ("r3dm-test-" + std::to_string(getpid())), ec);
    }
  } cleanup;
  return p;
}

std::map<std::string, std::string> read_tree(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    std::ifstream f(e.path(), std::ios::binary);
    std::ostringstream s;
    s << f.rdbuf();
    out[fs::relative(e.path(), dir).string()] = s.str();
  }
  return out;
}

SynthOptions small_options(const fs::path& out) {
  SynthOptions o;
  o.out = out;
  o.extent =
      std::array<double, 4>{536576.0 + 256, 6474752.0 + 256, 536576.0 + 512, 6474752.0 + 512};
  o.levels = 3;
  o.texture_size = 32;
  return o;
}

std::optional<Plan> plan_manifest(const fs::path& file, const std::string& text,
                                  const fs::path& dataset, Diagnostics& diags) {
  spit(file, text);
  return plan_manifest_file(file.string(), dataset.string(), diags);
}

const char* const kPadManifest = R"(schema_version = 1
crs = "EPSG:3006+5613"

[[edit]]
id = "pad"
kind = "flatten"
height = 70.0
blend = 6.0

[edit.footprint]
polygon = [[536870.5, 6475040.5], [536930.5, 6475047.0], [536925.0, 6475101.5], [536880.0, 6475090.0]]
)";

const char* const kDykeEdit = R"(
[[edit]]
id = "dyke"
kind = "offset"
dz = 2.5

[edit.footprint]
polygon = [[536990.0, 6475150.0], [537060.0, 6475150.0], [537060.0, 6475170.0], [536990.0, 6475170.0]]
)";

std::string sha_tree(const fs::path& dir, const std::set<std::string>& except) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) return "(absent)";
  std::string all;
  for (const auto& [path, bytes] : read_tree(dir))
    if (!except.count(path)) all += path + " " + sha256_hex(bytes) + "\n";
  return sha256_hex(all);
}

std::string shared_data(const std::string& rel) {
  const fs::path p = fs::path(R3DM_SHARED_DATA) / rel;
  return fs::exists(p) ? p.string() : std::string();
}

int run(const std::string& command, std::string* output) {
  FILE* p = popen((command + " 2>&1").c_str(), "r");
  if (!p) return -1;
  std::string out;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  const int st = pclose(p);
  if (output) *output = out;
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

std::string slurp(const fs::path& file) {
  std::ifstream f(file, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

void spit(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file, std::ios::binary) << text;
}

void expect_golden(const fs::path& golden, const std::string& got, const std::string& what) {
  if (std::getenv("R3DM_UPDATE_GOLDEN")) {
    if (golden.has_parent_path()) fs::create_directories(golden.parent_path());
    std::ofstream(golden, std::ios::binary) << got;
    return;
  }
  std::ifstream in(golden, std::ios::binary);
  ASSERT_TRUE(in) << "missing " << golden << " (run with R3DM_UPDATE_GOLDEN=1)";
  std::ostringstream recorded;
  recorded << in.rdbuf();
  EXPECT_EQ(got, recorded.str()) << what << " changed (" << golden << ")";
}

std::map<TileKey, TileMesh> level_meshes(const std::filesystem::path& ds, int level) {
  std::map<TileKey, TileMesh> out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(ds)) {
    if (e.path().extension() != ".osgb") continue;
    auto n = read_node(e.path());
    if (!n.ok()) {
      ADD_FAILURE() << e.path() << ": " << n.status().message();
      continue;
    }
    for (auto& [name, t] : find_transforms(n->get())) {
      auto k = TileKey::parse(name);
      if (!k || k->level != level) continue;
      auto mesh = read_tile_mesh(*t);
      if (mesh.ok())
        out[*k] = *mesh;
      else
        ADD_FAILURE() << e.path() << " " << name << ": " << mesh.status().message();
    }
  }
  return out;
}

std::optional<double> LevelSurface::at(double x, double y) const {
  for (const auto& t : tiles)
    if (auto z = t->height(x, y)) return z;
  return std::nullopt;
}

LevelSurface level_surface(const std::filesystem::path& ds, int level) {
  LevelSurface s;
  for (const auto& [k, m] : level_meshes(ds, level)) s.meshes.push_back(exec::load_work(m).mesh);
  for (const WorldMesh& m : s.meshes) s.tiles.push_back(std::make_unique<MeshSurface>(m));
  return s;
}

int cli_in(const fs::path& dir, const std::string& args, std::string* output) {
  return run("cd '" + dir.string() + "' && timeout 30 " + std::string(R3DM_CLI) + " " + args,
             output);
}

fs::path fresh_copy(const fs::path& from, const fs::path& to) {
  fs::remove_all(to);
  fs::copy(from, to, fs::copy_options::recursive);
  return to;
}

}  // namespace r3dm::test
