// Incremental builds: a random sequence of manifest changes (add, remove, modify, reorder,
// disable, a model file's content), each built into the same OUT, equals a clean build after
// every step; and explain says why.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <osg/Geode>
#include <osg/Geometry>
#include <random>
#include <set>
#include <sstream>

#include "runtime/tile_io.h"
#include "tests/test_util.h"

namespace r3dm {
namespace {

namespace fs = std::filesystem;

const std::string kCli = R3DM_CLI;

struct EditSpec {
  std::string id, kind;  // flatten, offset, model
  double x = 0, y = 0, size = 20, value = 1, blend = 0;
  std::string propagate = "direct";
  int order = 0;
  bool enabled = true;
};

std::string toml(const std::vector<EditSpec>& edits) {
  std::ostringstream o;
  o << "schema_version = 1\ncrs = \"EPSG:3006+5613\"\n";
  for (const EditSpec& e : edits) {
    o << "\n[[edit]]\nid = \"" << e.id << "\"\nkind = \"" << e.kind << "\"\n";
    if (!e.enabled) o << "enabled = false\n";
    if (e.order) o << "order = " << e.order << "\n";
    if (e.kind == "model") {
      o << "source = \"tower.obj\"\nposition = [" << e.x << ", " << e.y
        << ", \"terrain\"]\nheading = " << e.value * 10 << "\n";
      continue;
    }
    if (e.kind == "flatten")
      o << "height = " << (e.value > 2 ? "\"min\"" : std::to_string(60 + e.value)) << "\n";
    else
      o << "dz = " << e.value << "\n";
    o << "blend = " << e.blend << "\npropagate = \"" << e.propagate
      << "\"\n\n[edit.footprint]\npolygon = [[" << e.x << ", " << e.y << "], [" << e.x + e.size
      << ", " << e.y << "], [" << e.x + e.size << ", " << e.y + e.size * 0.7 << "], [" << e.x
      << ", " << e.y + e.size << "]]\n";
  }
  return o.str();
}

std::map<std::string, std::string> result_of(const fs::path& out) {
  auto t = test::read_tree(out);
  t.erase("r3dm-edit.explain.json");  // the one file that says how it was built
  return t;
}

// A source file of the finest file level raised by 0.5 m (a re-survey of that area): its parent
// files must follow, whether or not an edit touches them.
// Picked among the files the last build rewrote, so that a rebuilt child meets a parent whose
// own inputs did not change.
void raise_source_tile(const fs::path& src, const fs::path& last_out, unsigned pick) {
  std::string lock;
  test::run("cat " + (last_out / "r3dm-edit.lock").string(), &lock);
  std::set<std::string> edited;
  // The "files" records: lines  "14/X/map_14_X_Y.osgb": {
  std::istringstream lines(lock);
  for (std::string line; std::getline(lines, line);) {
    const size_t q = line.find("\"14/");
    if (q == std::string::npos || line.find(".osgb\": {") == std::string::npos) continue;
    edited.insert(line.substr(q + 1, line.find('"', q + 1) - q - 1));
  }
  if (edited.empty()) return;
  auto at = edited.begin();
  std::advance(at, long(pick % edited.size()));
  const fs::path f = src / *at;
  auto n = read_node(f);
  ASSERT_TRUE(n.ok()) << n.status().message();
  for (osg::MatrixTransform* t : find_transforms_all(n->get())) {
    auto* g = t->getChild(0)->asGeode()->getDrawable(0)->asGeometry();
    auto* v = dynamic_cast<osg::Vec3Array*>(g->getVertexArray());
    for (auto& p : *v) p.z() += 0.5f;
    v->dirty();
  }
  ASSERT_TRUE(write_node(**n, f).ok());
}

TEST(Incremental, FiftyRandomChangesEachEqualACleanBuild) {
  const fs::path dir = test::temp_dir("incremental");
  SynthOptions so = test::small_options(dir / "src");
  so.extent = std::array<double, 4>{536832.0, 6475008.0, 537344.0, 6475520.0};  // 20 files
  ASSERT_TRUE(synth(so).ok());
  const fs::path models = fs::path(R3DM_SOURCE_DIR) / "edits/models";
  fs::copy_file(models / "arrow_tower.obj", dir / "tower.obj");
  fs::copy_file(models / "arrow_tower.mtl", dir / "arrow_tower.mtl");
  std::mt19937 rng(20261214);
  auto uni = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  std::vector<EditSpec> edits;
  int next_id = 0;
  auto fresh = [&] {
    EditSpec e;
    e.id = "e" + std::to_string(next_id++);
    const int k = int(rng() % 6);
    e.kind = k == 0 ? "model" : k < 3 ? "offset" : "flatten";
    e.x = uni(536850, 537300), e.y = uni(6475030, 6475470), e.size = uni(8, 40),
    e.value = uni(0.5, 3.0), e.blend = uni(0, 6);
    const char* modes[] = {"direct", "direct", "linear", "nearest", "raycast"};
    if (e.kind != "model") e.propagate = modes[rng() % 5];
    return e;
  };
  for (int i = 0; i < 4; ++i) edits.push_back(fresh());
  const std::string build =
      "cd '" + dir.string() + "' && " + kCli + " build -q m.toml --dataset src ";
  size_t kept_total = 0;
  std::string log;
  for (int step = 0; step < 50; ++step) {
    const int op = int(rng() % 8);
    std::string what;
    if (op == 0 || edits.size() < 2)
      edits.push_back(fresh()), what = "add";
    else if (op == 1)
      edits.erase(edits.begin() + long(rng() % edits.size())), what = "remove";
    else if (op == 2)
      edits[rng() % edits.size()].value += 0.25, what = "modify value";
    else if (op == 3)
      edits[rng() % edits.size()].blend += 1.5, what = "modify blend";
    else if (op == 4)
      std::swap(edits[rng() % edits.size()], edits[rng() % edits.size()]), what = "reorder";
    else if (op == 5)
      edits[rng() % edits.size()].enabled ^= true, what = "disable/enable";
    else if (op == 6)
      raise_source_tile(dir / "src", dir / "inc", unsigned(rng() % 1000)), what = "source tile";
    else {  // a model file's content: the tower grows
      std::ifstream in(dir / "tower.obj");
      std::ostringstream text;
      for (std::string line; std::getline(in, line);) {
        double x, y, z;
        if (line.rfind("v ", 0) == 0 &&
            std::sscanf(line.c_str(), "v %lf %lf %lf", &x, &y, &z) == 3) {
          char b[128];
          std::snprintf(b, sizeof b, "v %.6f %.6f %.6f", x, y, z * 1.1);
          line = b;
        }
        text << line << "\n";
      }
      in.close();
      fs::remove(dir / "tower.obj");
      std::ofstream(dir / "tower.obj") << text.str();
      what = "model file";
    }
    fs::remove(dir / "m.toml");
    std::ofstream(dir / "m.toml") << toml(edits);
    ASSERT_EQ(test::run(build + "--out inc", &log), 0)
        << "step " << step << " (" << what << "): " << log;
    ASSERT_EQ(test::run(build + "--clean --out clean", &log), 0) << "step " << step << ": " << log;
    ASSERT_TRUE(result_of(dir / "inc") == result_of(dir / "clean"))
        << "step " << step << " (" << what << "): incremental differs from clean";
    std::string why;
    test::run(kCli + " explain " + (dir / "inc").string(), &why);
    size_t rebuilt = 0, kept = 0;
    const size_t tail = why.rfind('\n', why.size() - 2);
    ASSERT_EQ(std::sscanf(why.c_str() + (tail == std::string::npos ? 0 : tail + 1),
                          "%zu rebuilt, %zu kept", &rebuilt, &kept),
              2)
        << why;
    kept_total += kept;
    if (std::getenv("R3DM_TEST_VERBOSE"))
      std::fprintf(stderr, "step %d %s: %zu rebuilt, %zu kept\n", step, what.c_str(), rebuilt,
                   kept);
  }
  EXPECT_GT(kept_total, 50u) << "incremental builds kept almost nothing";
}

// A small dataset at dir/src and one pad flattened on it, built into dir/inc; the build command
// for more builds of it (append "--out OUT").
std::string pad_built_into_inc(const fs::path& dir) {
  EXPECT_TRUE(synth(test::small_options(dir / "src")).ok());
  EditSpec a{"pad", "flatten", 536870, 6475040, 40, 1.0, 6.0};
  std::ofstream(dir / "m.toml") << toml({a});
  const std::string build =
      "cd '" + dir.string() + "' && " + kCli + " build -q m.toml --dataset src ";
  std::string log;
  EXPECT_EQ(test::run(build + "--out inc", &log), 0) << log;
  return build;
}

// Only a child's source changed (the parent's own inputs did not): the parent takes the child's
// new bounds, so it must be rebuilt too.
TEST(Incremental, AChildsSourceChangeRebuildsItsParent) {
  const fs::path dir = test::temp_dir("incremental_child");
  const std::string build = pad_built_into_inc(dir);
  std::string log;
  raise_source_tile(dir / "src", dir / "inc", 0);
  ASSERT_EQ(test::run(build + "--out inc", &log), 0) << log;
  ASSERT_EQ(test::run(build + "--clean --out clean", &log), 0) << log;
  EXPECT_TRUE(result_of(dir / "inc") == result_of(dir / "clean"));
  ASSERT_EQ(test::run(kCli + " explain " + (dir / "inc").string(), &log), 0) << log;
  EXPECT_NE(log.find("13/2097/map_13_2097_25293.osgb: rebuilt"), std::string::npos) << log;
  EXPECT_NE(log.find("child file 14/4194/map_14_4194_50586.osgb changed"), std::string::npos)
      << log;
  EXPECT_NE(log.find("the source tile file changed"), std::string::npos) << log;
}

// A kept file's bounds come from the previous lock file: a value changed in it (by hand, by a
// damaged copy) must not reach the rebuilt parent. The records carry their checksum; a lock
// whose records no longer match is not used, and the build is a clean one.
TEST(Incremental, AnEditedLockFileIsNotTrusted) {
  const fs::path dir = test::temp_dir("incremental_lock");
  const std::string build = pad_built_into_inc(dir);
  std::string log;
  // One z bound of a record, changed in place (the lock is a new file: OUT's may be links).
  std::string lock = test::slurp(dir / "inc" / "r3dm-edit.lock");
  const size_t z = lock.find("\"z\": [");
  ASSERT_NE(z, std::string::npos);
  const size_t digit = lock.find("0x1.", z) + 4;  // (hex floats: the first fraction digit)
  ASSERT_LT(digit, lock.size());
  lock[digit] = lock[digit] == '0' ? '1' : '0';
  fs::remove(dir / "inc" / "r3dm-edit.lock");
  test::spit(dir / "inc" / "r3dm-edit.lock", lock);
  ASSERT_EQ(test::run(build + "--out inc", &log), 0) << log;
  ASSERT_EQ(test::run(build + "--clean --out clean", &log), 0) << log;
  EXPECT_TRUE(result_of(dir / "inc") == result_of(dir / "clean"));
  ASSERT_EQ(test::run(kCli + " explain " + (dir / "inc").string(), &log), 0) << log;
  EXPECT_NE(log.find("do not match their checksum"), std::string::npos) << log;
}

TEST(Incremental, ExplainSaysWhatChanged) {
  const fs::path dir = test::temp_dir("explain");
  ASSERT_TRUE(synth(test::small_options(dir / "src")).ok());
  EditSpec a{"pad", "flatten", 536870, 6475040, 40, 1.0, 6.0},
      b{"dyke", "offset", 536990, 6475150, 30, 2.5, 0.0};
  std::ofstream(dir / "m.toml") << toml({a, b});
  const std::string build =
      "cd '" + dir.string() + "' && " + kCli + " build -q m.toml --dataset src --out out";
  std::string log;
  ASSERT_EQ(test::run(build, &log), 0) << log;
  a.blend = 12.0;
  fs::remove(dir / "m.toml");
  std::ofstream(dir / "m.toml") << toml({a, b});
  ASSERT_EQ(test::run(build, &log), 0) << log;
  ASSERT_EQ(test::run(kCli + " explain " + (dir / "out").string(), &log), 0) << log;
  EXPECT_NE(log.find("edit 'pad' modified: blend 6.0000 -> 12.0000"), std::string::npos) << log;
  EXPECT_NE(log.find("14/4195/map_14_4195_50587.osgb: kept"), std::string::npos)
      << log;  // only the dyke there
  ASSERT_EQ(
      test::run(kCli + " explain --json " + (dir / "out").string() + " map_15_8390_101174", &log),
      0)
      << log;
  EXPECT_NE(log.find("\"status\": \"kept\""), std::string::npos) << log;
  EXPECT_EQ(log.find("map_13_"), std::string::npos) << "a tile selects only its file: " << log;
  EXPECT_EQ(test::run(kCli + " explain " + (dir / "out").string() + " map_99_1_1", &log), 1) << log;
  EXPECT_NE(log.find("neither a file nor a tile"), std::string::npos) << log;
}

}  // namespace
}  // namespace r3dm
