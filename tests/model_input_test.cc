// Hostile model files (a red-team round on model and patch loading): every format is refused
// with a message naming the file, before any plugin, bound computation or tile walk can crash,
// hang or publish a non-finite vertex. Files are generated here, a few hundred bytes each.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <osg/Geode>
#include <osg/Geometry>
#include <osg/MatrixTransform>
#include <thread>

#include "compiler/validate.h"
#include "runtime/model_io.h"
#include "runtime/model_pieces.h"
#include "runtime/obj_check.h"
#include "runtime/synth/synth.h"
#include "runtime/tile_io.h"
#include "tests/test_util.h"

namespace r3dm {
namespace {

namespace fs = std::filesystem;

bool has(const std::string& got, const std::string& part) {
  return got.find(part) != std::string::npos;
}

// One triangle with the given vertex 2 and index 2, under a transform scaling by `scale`.
osg::ref_ptr<osg::Node> triangle(osg::Vec3 v2, unsigned index2, double scale = 1) {
  osg::ref_ptr<osg::Geometry> g = new osg::Geometry;
  g->setName("tri");
  auto* v = new osg::Vec3Array;
  v->push_back({0, 0, 0});
  v->push_back({1, 0, 0});
  v->push_back(v2);
  g->setVertexArray(v);
  auto* de = new osg::DrawElementsUInt(GL_TRIANGLES);
  for (unsigned i : {0u, 1u, index2}) de->push_back(i);
  g->addPrimitiveSet(de);
  osg::ref_ptr<osg::Geode> geode = new osg::Geode;
  geode->addDrawable(g.get());
  osg::ref_ptr<osg::MatrixTransform> t = new osg::MatrixTransform;
  t->setMatrix(osg::Matrixd::scale(scale, scale, scale));
  t->addChild(geode.get());
  return t;
}

std::string read_error(const fs::path& file) {
  auto n = read_model(file.string());
  return n.ok() ? "ok" : n.status().message();
}

TEST(ModelInput, OsgNativeModelsGetTheTileGeometryChecks) {
  const fs::path dir = test::temp_dir("model_input_osg");
  for (const char* ext : {"osgb", "osgt"}) {
    auto write = [&](const std::string& name, osg::Node& n) {
      const fs::path f = dir / (name + "." + ext);
      EXPECT_TRUE(write_node(n, f).ok());
      return f;
    };
    EXPECT_EQ(read_error(write("ok", *triangle({0, 1, 0}, 2))), "ok");
    // An index past the vertices: ComputeBound::drawElements read past the array (SIGSEGV).
    const std::string bad = read_error(write("badidx", *triangle({0, 1, 0}, 99999)));
    EXPECT_TRUE(
        has(bad, "corrupt model: geometry 'tri' of transform '' triangle index out of range"))
        << bad;
    if (std::string(ext) == "osgb") {  // (.osgt reads "nan" back as a number)
      const std::string nan =
          read_error(write("nan", *triangle({0, std::numeric_limits<float>::quiet_NaN(), 0}, 2)));
      EXPECT_TRUE(has(nan, "coordinates must be finite")) << nan;
    }
    const std::string far = read_error(write("far", *triangle({0, 1e30f, 0}, 2)));
    EXPECT_TRUE(has(far, "coordinates must be finite and within +-1e8")) << far;
    // Finite floats that a transform inside the model sends beyond the range.
    const std::string scaled = read_error(write("scaled", *triangle({0, 1, 0}, 2, 1e300)));
    EXPECT_TRUE(has(scaled, "after the model's own transforms")) << scaled;
  }
  // A truncated binary file: an error in well under a second, not a parse that loops.
  std::string bytes = test::slurp(dir / "ok.osgb");
  test::spit(dir / "cut.osgb", bytes.substr(0, bytes.size() / 2));
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_NE(read_error(dir / "cut.osgb"), "ok");
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5));
}

TEST(ModelInput, ObjAndStlVerticesMustBeFiniteFloatsWithinRange) {
  const fs::path dir = test::temp_dir("model_input_obj");
  const std::pair<const char*, const char*> cases[] = {
      {"v 0 0 1e308", "beyond the range of a float"},
      {"v 0 0 1e39", "beyond the range of a float"},
      {"v 0 0 1e30", "coordinates must be within +-1e8"},  // a patch vertex at z = 1e30
  };
  for (const auto& [v, why] : cases) {
    test::spit(dir / "m.obj", std::string(v) + "\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    const std::string got = read_error(dir / "m.obj");
    EXPECT_TRUE(has(got, "m.obj:1:7: '")) << got;
    EXPECT_TRUE(has(got, why)) << got;
  }
  // Binary STL: 80 bytes of header, a count, then normal, three corners and two bytes a facet.
  std::string stl(80, ' ');
  const uint32_t one = 1;
  stl.append(reinterpret_cast<const char*>(&one), 4);
  const float facet[12] = {0, 0, 1, 0, 0, 0, 1, 0, 0, 0, std::nanf(""), 0};
  stl.append(reinterpret_cast<const char*>(facet), sizeof facet);
  stl.append(2, '\0');
  test::spit(dir / "nan.stl", stl);
  // The plugin merges the NaN corner away and keeps the NaN normal it computed from it.
  const std::string got = read_error(dir / "nan.stl");
  EXPECT_TRUE(has(got, "nan.stl: corrupt model: ")) << got;
  EXPECT_TRUE(has(got, "has a non-finite normal")) << got;
}

// A glTF triangle whose buffer is `uri` (44 bytes: three float positions, three short indices).
std::string gltf(const std::string& uri, const std::string& node = R"({"mesh": 0})") {
  return R"({"asset": {"version": "2.0"}, "scenes": [{"nodes": [0]}], "scene": 0, "nodes": [)" +
         node +
         R"(], "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
"buffers": [{"uri": ")" +
         uri + R"(", "byteLength": 44}], "bufferViews": [{"buffer": 0, "byteLength": 36},
{"buffer": 0, "byteOffset": 36, "byteLength": 6}], "accessors": [{"bufferView": 0,
"componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
{"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}]})";
}

std::string triangle_bin(float x0) {
  const float v[9] = {x0, 0, 0, 1, 0, 0, 0, 1, 0};
  const uint16_t i[4] = {0, 1, 2, 0};
  std::string b(reinterpret_cast<const char*>(v), sizeof v);
  b.append(reinterpret_cast<const char*>(i), sizeof i);
  return b;
}

TEST(ModelInput, GltfBuffersAreRegularFilesAndFiniteAfterTheirMatrices) {
  const fs::path dir = test::temp_dir("model_input_gltf");
  test::spit(dir / "ok.bin", triangle_bin(0));
  test::spit(dir / "ok.gltf", gltf("ok.bin"));
  EXPECT_EQ(read_error(dir / "ok.gltf"), "ok");
  // A FIFO: tinygltf's own existence test opened it and blocked until a writer came. A writer
  // comes after 5 s here, so a regression fails instead of hanging.
  ASSERT_EQ(::mkfifo((dir / "fifo.bin").c_str(), 0600), 0);
  test::spit(dir / "fifo.gltf", gltf("fifo.bin"));
  std::atomic<bool> done{false};
  std::thread unblock([&] {
    for (int i = 0; i < 50 && !done; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (done) return;
    const int fd = ::open((dir / "fifo.bin").c_str(), O_WRONLY | O_NONBLOCK);
    if (fd >= 0) ::close(fd);
  });
  const auto t0 = std::chrono::steady_clock::now();
  const std::string fifo = read_error(dir / "fifo.gltf");
  done = true;
  unblock.join();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(4)) << fifo;
  EXPECT_TRUE(has(fifo, "is not a regular file (a FIFO)")) << fifo;
  // An absolute URI to a file that exists: said so, not "File not found".
  test::spit(dir / "abs.gltf", gltf((dir / "ok.bin").string()));
  const std::string abs = read_error(dir / "abs.gltf");
  EXPECT_TRUE(has(abs, "is an absolute path")) << abs;
  // NaN positions, and a matrix that sends finite positions to infinity.
  test::spit(dir / "nan.bin", triangle_bin(std::nanf("")));
  test::spit(dir / "nan.gltf", gltf("nan.bin"));
  EXPECT_TRUE(has(read_error(dir / "nan.gltf"), "coordinates must be finite"));
  test::spit(dir / "huge.gltf",
             gltf("ok.bin", R"({"mesh": 0, "matrix": [1e308, 0, 0, 0, 0, 1e308, 0, 0, 0, 0,
1e308, 0, 0, 0, 0, 1]})"));
  const std::string huge = read_error(dir / "huge.gltf");
  EXPECT_TRUE(has(huge, "after the model's own transforms")) << huge;
}

TEST(ModelInput, APlacementThatLeavesTheRangeIsAnError) {
  const fs::path dir = test::temp_dir("model_input_place");
  test::spit(dir / "m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  std::array<double, 16> scale{};
  scale[0] = scale[5] = scale[10] = 1e300, scale[15] = 1;
  auto p = load_model_pieces((dir / "m.obj").string(), scale);
  ASSERT_FALSE(p.ok());
  EXPECT_TRUE(has(p.status().message(), "placed in the dataset, a vertex lies at"))
      << p.status().message();
}

TEST(ModelInput, PlanRefusesAModelSpanningMoreThan100Km) {
  const fs::path dir = test::temp_dir("model_input_wide");
  ASSERT_TRUE(synth(test::small_options(dir / "src")).ok());
  const std::string edit =
      "schema_version = 1\ncrs = \"EPSG:3006+5613\"\n[[edit]]\nid = \"wide\"\nkind = "
      "\"model\"\nsource = \"wide.obj\"\nposition = [537000.0, 6475200.0, 70.0]\n";
  // 1e6 m wide (a model in millimetres read as metres): plan walked tiles for minutes.
  test::spit(dir / "wide.obj", "v 0 0 0\nv 1e6 0 0\nv 0 1e6 0\nf 1 2 3\n");
  Diagnostics d;
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(test::plan_manifest(dir / "m.toml", edit, dir / "src", d));
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(10));
  EXPECT_TRUE(has(d.render(), "placed spans 1000000 m, more than the 100 km")) << d.render();
}

TEST(ModelInput, ADirectoryOrADeviceAsSourceIsSaidSo) {
  const fs::path dir = test::temp_dir("model_input_dir");
  fs::create_directories(dir / "models");
  const std::string head = "schema_version = 1\ncrs = \"EPSG:3006+5613\"\n[[edit]]\nid = \"t\"\n";
  const std::pair<const char*, const char*> cases[] = {
      {"kind = \"model\"\nsource = \"models\"\nposition = [537276.0, 6475362.0, 70.0]\n",
       "model file 'models' is a directory"},
      {"kind = \"model\"\nsource = \"/dev/zero\"\nposition = [537276.0, 6475362.0, 70.0]\n",
       "model file '/dev/zero' is not a regular file (a character device)"},
      {"kind = \"patch\"\nsource = \"models\"\n", "patch file 'models' is a directory"},
  };
  for (const auto& [edit, why] : cases) {
    test::spit(dir / "m.toml", head + edit);
    Diagnostics d;
    Manifest m;
    EXPECT_FALSE(load_manifest((dir / "m.toml").string(), ValidateOptions{}, d, m));
    EXPECT_TRUE(has(d.render(), why)) << d.render();
    EXPECT_FALSE(has(d.render(), "format ''")) << d.render();
  }
}

// Empty and undecodable files a model uses: an error naming the file, never a crash (an empty
// .glb made tinygltf throw) or a model published without its texture (osgdb_obj drops a texture
// it cannot decode).
TEST(ModelInput, EmptyOrUndecodableFilesAreErrorsNotCrashes) {
  const fs::path dir = test::temp_dir("model_input_empty");
  test::spit(dir / "empty.glb", "");
  EXPECT_TRUE(has(read_error(dir / "empty.glb"), "empty.glb: the file is empty (0 bytes)"));
  const std::string head = "schema_version = 1\ncrs = \"EPSG:3006+5613\"\n[[edit]]\nid = \"t\"\n";
  test::spit(dir / "m.toml", head +
                                 "kind = \"model\"\nsource = \"empty.glb\"\n"
                                 "position = [537276.0, 6475362.0, 70.0]\n");
  Diagnostics d;
  Manifest m;
  EXPECT_FALSE(load_manifest((dir / "m.toml").string(), ValidateOptions{}, d, m));
  EXPECT_TRUE(has(d.render(), "m.toml:6:10: error: the model file empty.glb is empty (0 bytes)"))
      << d.render();
  // An OBJ whose texture is text named .png, then an empty one.
  test::spit(dir / "t.mtl", "newmtl a\nmap_Kd tex.png\n");
  test::spit(dir / "t.obj",
             "mtllib t.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nusemtl a\n"
             "f 1/1 2/2 3/3\n");
  test::spit(dir / "tex.png", "this is not a PNG\n");
  std::string got = read_error(dir / "t.obj");
  EXPECT_TRUE(has(got, "tex.png cannot be decoded")) << got;
  test::spit(dir / "tex.png", "");
  got = read_error(dir / "t.obj");
  EXPECT_TRUE(has(got, "t.mtl:2:8: texture 'tex.png' is empty (0 bytes)")) << got;
  // A glTF texture whose image file is missing says which.
  std::string g = gltf("ok.bin");
  test::spit(dir / "ok.bin", triangle_bin(0));
  const std::string position = R"("POSITION": 0})";
  g.replace(g.find(position), position.size(), R"("POSITION": 0, "TEXCOORD_0": 2}, "material": 0)");
  // (The accessor of the texture coordinates in the accessors, the last array; then the rest.)
  g.insert(g.rfind(']'),
           R"(, {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC2"})");
  g.insert(g.rfind('}'), R"(, "materials": [{"pbrMetallicRoughness": {"baseColorTexture":
{"index": 0}}}], "textures": [{"source": 0}], "images": [{"uri": "gone.png"}])");
  test::spit(dir / "t.gltf", g);
  got = read_error(dir / "t.gltf");
  EXPECT_TRUE(has(got, "image 0 ('gone.png') was not loaded")) << got;
}

}  // namespace
}  // namespace r3dm
