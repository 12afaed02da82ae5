#include "runtime/gltf_io.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <osg/Geode>
#include <osg/Geometry>
#include <osg/MatrixTransform>
#include <osg/Texture2D>
#include <osgDB/WriteFile>
#include <sstream>

#include "compiler/validate.h"
#include "runtime/model_io.h"
#include "runtime/model_pieces.h"
#include "tests/test_util.h"

namespace r3dm {
namespace {

namespace fs = std::filesystem;

std::string bytes_of(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void put(std::string& b, const void* p, size_t n) { b.append(static_cast<const char*>(p), n); }
template <typename T>
void put_all(std::string& b, std::initializer_list<T> v) {
  for (T x : v) put(b, &x, sizeof x);
}
void pad4(std::string& b, char c) {
  while (b.size() % 4) b.push_back(c);
}

// A GLB file: the JSON chunk and one BIN chunk, as glTF 2.0 section 4.4 lays them out.
std::string glb(std::string json, std::string bin) {
  pad4(json, ' ');
  pad4(bin, '\0');
  std::string out = "glTF";
  const uint32_t version = 2, total = uint32_t(12 + 8 + json.size() + 8 + bin.size());
  put(out, &version, 4);
  put(out, &total, 4);
  const uint32_t jl = uint32_t(json.size()), jt = 0x4E4F534A, bl = uint32_t(bin.size()),
                 bt = 0x004E4942;
  put(out, &jl, 4);
  put(out, &jt, 4);
  out += json;
  put(out, &bl, 4);
  put(out, &bt, 4);
  out += bin;
  return out;
}

// A 2 x 2 PNG: red, green on the top row; blue, white on the bottom row (as seen in a viewer).
std::string png_2x2(const fs::path& dir) {
  osg::ref_ptr<osg::Image> img = new osg::Image;
  img->allocateImage(2, 2, 1, GL_RGB, GL_UNSIGNED_BYTE);
  // OSG writes row 0 of its data at the bottom of the PNG.
  const unsigned char rows[2][6] = {{0, 0, 255, 255, 255, 255}, {255, 0, 0, 0, 255, 0}};
  std::memcpy(img->data(0, 0), rows[0], 6);
  std::memcpy(img->data(0, 1), rows[1], 6);
  const fs::path f = dir / "tex.png";
  EXPECT_TRUE(osgDB::writeImageFile(*img, f.string()));
  return bytes_of(f);
}

// A unit quad (z = 0) with normals, texture coordinates and 16-bit indices, textured, with a
// base colour factor, under one node translated by (10, 0, 0) and scaled by 2.
fs::path textured_glb(const fs::path& dir) {
  std::string bin;
  put_all<float>(bin, {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0});  // 48 bytes positions
  put_all<float>(bin, {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1});  // 48 normals
  put_all<float>(bin, {0, 1, 1, 1, 1, 0, 0, 0});              // 32 uv
  put_all<uint16_t>(bin, {0, 1, 2, 0, 2, 3});                 // 12 indices
  const size_t image_at = bin.size();
  const std::string png = png_2x2(dir);
  bin += png;
  std::ostringstream j;
  j << R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],)"
    << R"("nodes":[{"name":"house","mesh":0,"translation":[10,0,0],"scale":[2,2,2]}],)"
    << R"("meshes":[{"name":"quad","primitives":[{"attributes":{"POSITION":0,"NORMAL":1,"TEXCOORD_0":2},"indices":3,"material":0}]}],)"
    << R"("materials":[{"pbrMetallicRoughness":{"baseColorFactor":[0.5,1,1,1],"baseColorTexture":{"index":0}}}],)"
    << R"("textures":[{"source":0,"sampler":0}],"samplers":[{"wrapS":33071,"wrapT":33071}],)"
    << R"("images":[{"bufferView":4,"mimeType":"image/png"}],)"
    << R"("accessors":[{"bufferView":0,"componentType":5126,"count":4,"type":"VEC3","min":[0,0,0],"max":[1,1,0]},)"
    << R"({"bufferView":1,"componentType":5126,"count":4,"type":"VEC3"},)"
    << R"({"bufferView":2,"componentType":5126,"count":4,"type":"VEC2"},)"
    << R"({"bufferView":3,"componentType":5123,"count":6,"type":"SCALAR"}],)"
    << R"("bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":48},{"buffer":0,"byteOffset":48,"byteLength":48},)"
    << R"({"buffer":0,"byteOffset":96,"byteLength":32},{"buffer":0,"byteOffset":128,"byteLength":12},)"
    << R"({"buffer":0,"byteOffset":)" << image_at << R"(,"byteLength":)" << png.size() << "}],"
    << R"("buffers":[{"byteLength":)" << bin.size() << "}]}";
  const fs::path f = dir / "house.glb";
  std::ofstream(f, std::ios::binary) << glb(j.str(), bin);
  return f;
}

// One triangle with vertex colours, instanced by two child nodes of a translated parent, in a
// .gltf with its buffer in a .bin file beside it (or wherever `uri` says).
fs::path multi_node_gltf(const fs::path& dir, const std::string& uri = "tri.bin") {
  std::string bin;
  put_all<float>(bin, {0, 0, 0, 1, 0, 0, 0, 1, 0});           // 36 positions
  put_all<float>(bin, {1, 0, 0, 1, 0, 1, 0, 1, 0, 0, 1, 1});  // 48 COLOR_0 (VEC4)
  std::ofstream(dir / "tri.bin", std::ios::binary) << bin;
  // Node "b": a column-major matrix turning +x into +y (90 degrees about z), then moving by (0, 3,
  // 0).
  const std::string json = R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],
    "nodes":[{"name":"parent","translation":[0,0,5],"children":[1,2]},
             {"name":"a","mesh":0,"translation":[1,0,0]},
             {"name":"b","mesh":0,"matrix":[0,1,0,0, -1,0,0,0, 0,0,1,0, 0,3,0,1]}],
    "meshes":[{"primitives":[{"attributes":{"POSITION":0,"COLOR_0":1},"material":0}]}],
    "materials":[{"pbrMetallicRoughness":{"baseColorFactor":[1,1,1,0.5]}}],
    "accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"},
                 {"bufferView":1,"componentType":5126,"count":3,"type":"VEC4"}],
    "bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":36},{"buffer":0,"byteOffset":36,"byteLength":48}],
    "buffers":[{"byteLength":84,"uri":")" +
                           uri + R"("}]})";
  const fs::path f = dir / "pair.gltf";
  std::ofstream(f) << json;
  return f;
}

const std::array<double, 16> kIdentity = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};

TEST(Gltf, TexturedGlbWithNodeTransformAndBaseColour) {
  const fs::path dir = test::temp_dir("gltf_glb");
  const fs::path f = textured_glb(dir);
  auto n = read_model(f.string());  // through model_io's dispatch, as the build reads models
  ASSERT_TRUE(n.ok()) << n.status().message();
  auto b = model_bounds(**n);
  ASSERT_TRUE(b.ok());
  EXPECT_NEAR(b->min[0], 10, 1e-6);
  EXPECT_NEAR(b->max[0], 12, 1e-6);
  EXPECT_NEAR(b->max[1], 2, 1e-6);
  EXPECT_NEAR(b->max[2], 0, 1e-6);
  auto* t = dynamic_cast<osg::MatrixTransform*>((*n)->asGroup()->getChild(0));
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->getName(), "house");
  auto* geode = dynamic_cast<osg::Geode*>(t->getChild(0));
  ASSERT_NE(geode, nullptr);
  osg::Geometry* g = geode->getDrawable(0)->asGeometry();
  ASSERT_NE(g, nullptr);
  auto* colors = dynamic_cast<osg::Vec4Array*>(g->getColorArray());
  ASSERT_TRUE(colors && colors->size() == 1);
  EXPECT_FLOAT_EQ((*colors)[0].r(), 0.5f);
  auto* normals = dynamic_cast<osg::Vec3Array*>(g->getNormalArray());
  ASSERT_TRUE(normals && normals->size() == 4);
  EXPECT_FLOAT_EQ((*normals)[2].z(), 1.0f);
  auto* tex = dynamic_cast<osg::Texture2D*>(
      g->getStateSet()->getTextureAttribute(0, osg::StateAttribute::TEXTURE));
  ASSERT_NE(tex, nullptr);
  EXPECT_EQ(tex->getWrap(osg::Texture::WRAP_S), osg::Texture::CLAMP_TO_EDGE);
  const osg::Image* img = tex->getImage();
  ASSERT_TRUE(img && img->s() == 2 && img->t() == 2);
  // glTF uv (0, 0) is the image's top-left texel, red; it must be the texel OpenGL samples at t =
  // 0.
  const unsigned char* first = img->data(0, 0);
  EXPECT_EQ(int(first[0]), 255);
  EXPECT_EQ(int(first[1]), 0);
  const unsigned char* second_row = img->data(0, 1);
  EXPECT_EQ(int(second_row[2]), 255);  // blue, bottom-left
  auto* uv = dynamic_cast<osg::Vec2Array*>(g->getTexCoordArray(0));
  ASSERT_TRUE(uv && uv->size() == 4);
  EXPECT_FLOAT_EQ((*uv)[3].y(), 0.0f);  // vertex (0, 1) of the quad: the image's top edge
  // The pieces the build inserts carry the texture, the normals and the two triangles.
  auto pieces = load_model_pieces(f.string(), kIdentity);
  ASSERT_TRUE(pieces.ok()) << pieces.status().message();
  ASSERT_EQ(pieces->size(), 1u);
  EXPECT_EQ((*pieces)[0].tri.size(), 6u);
  EXPECT_EQ((*pieces)[0].uv.size(), 8u);
  EXPECT_EQ((*pieces)[0].normal.size(), 12u);
}

TEST(Gltf, MultiNodeSceneInstancesMeshesWithEachNodesTransform) {
  const fs::path dir = test::temp_dir("gltf_nodes");
  auto pieces = load_model_pieces(multi_node_gltf(dir).string(), kIdentity);
  ASSERT_TRUE(pieces.ok()) << pieces.status().message();
  ASSERT_EQ(pieces->size(), 2u);
  const ModelPiece& a = (*pieces)[0];
  const ModelPiece& b = (*pieces)[1];
  // a: translated by (1, 0, 0) and by the parent's (0, 0, 5).
  EXPECT_NEAR(a.xyz[3], 2, 1e-9);  // vertex (1, 0, 0)
  EXPECT_NEAR(a.xyz[5], 5, 1e-9);
  // b: vertex (1, 0, 0) turned to (0, 1, 0), moved to (0, 4, 5).
  EXPECT_NEAR(b.xyz[3], 0, 1e-9);
  EXPECT_NEAR(b.xyz[4], 4, 1e-9);
  EXPECT_NEAR(b.xyz[5], 5, 1e-9);
  // COLOR_0 times the base colour factor (alpha 0.5).
  ASSERT_EQ(a.color.size(), 12u);
  EXPECT_FLOAT_EQ(a.color[0], 1.0f);
  EXPECT_FLOAT_EQ(a.color[1], 0.0f);
  EXPECT_FLOAT_EQ(a.color[3], 0.5f);
  EXPECT_FLOAT_EQ(a.color[5], 1.0f);  // vertex 1 is green
}

TEST(Gltf, BufferOutsideTheModelsFolderIsRefused) {
  const fs::path dir = test::temp_dir("gltf_outside");
  fs::create_directories(dir / "model");
  multi_node_gltf(dir, "tri.bin");  // writes dir/tri.bin and dir/pair.gltf
  const fs::path f = multi_node_gltf(dir / "model", "../tri.bin");
  auto n = read_gltf(f.string());
  ASSERT_FALSE(n.ok());
  EXPECT_NE(n.status().message().find("inside the model's folder"), std::string::npos)
      << n.status().message();
}

TEST(Gltf, BadIndicesAndTruncatedFilesAreErrorsNamingTheFile) {
  const fs::path dir = test::temp_dir("gltf_bad");
  const fs::path f = textured_glb(dir);
  std::string bytes = bytes_of(f);
  // Index 3 of the quad becomes 9 (4 vertices): found in the BIN chunk after the 128 bytes of
  // arrays.
  const size_t bin_at = bytes.find("BIN") + 4;
  uint16_t nine = 9;
  std::memcpy(&bytes[bin_at + 128 + 2 * 5], &nine, 2);
  std::ofstream(dir / "bad.glb", std::ios::binary) << bytes;
  auto n = read_gltf((dir / "bad.glb").string());
  ASSERT_FALSE(n.ok());
  EXPECT_NE(n.status().message().find("bad.glb: index 9 is out of range (4 vertices)"),
            std::string::npos)
      << n.status().message();
  // Positions said to be 9 (the view holds 4): refused before any read past the view.
  std::string longer = bytes_of(f);
  const std::string from = R"("count":4,"type":"VEC3","min")";
  ASSERT_NE(longer.find(from), std::string::npos);
  longer.replace(longer.find(from), from.size(), R"("count":9,"type":"VEC3","min")");
  std::ofstream(dir / "long.glb", std::ios::binary) << longer;
  auto l = read_gltf((dir / "long.glb").string());
  ASSERT_FALSE(l.ok());
  EXPECT_NE(l.status().message().find("long.glb: accessor data lies outside its buffer"),
            std::string::npos)
      << l.status().message();
  std::ofstream(dir / "cut.glb", std::ios::binary) << bytes.substr(0, 40);
  auto c = read_gltf((dir / "cut.glb").string());
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.status().message().find("cut.glb: not a readable glTF 2.0 file"), std::string::npos)
      << c.status().message();
}

TEST(Gltf, GlbFromMemoryReadsNoFiles) {
  const fs::path dir = test::temp_dir("gltf_memory");
  const std::string bytes = bytes_of(textured_glb(dir));
  auto n = read_glb_memory(bytes, "mem.glb");
  ASSERT_TRUE(n.ok()) << n.status().message();
  auto b = model_bounds(**n);
  ASSERT_TRUE(b.ok());
  EXPECT_NEAR(b->max[0], 12, 1e-6);
  // The fuzz corpus holds this file: after changing the layout above, refresh it by running
  // this test once with R3DM_UPDATE_CORPUS=1.
  const fs::path corpus = fs::path(R3DM_SOURCE_DIR) / "tests/fuzz/corpus/gltf/house.glb";
  if (std::getenv("R3DM_UPDATE_CORPUS")) std::ofstream(corpus, std::ios::binary) << bytes;
  EXPECT_EQ(bytes_of(corpus), bytes) << "run this test with R3DM_UPDATE_CORPUS=1";
  // A GLB whose buffer is an external file: refused, nothing read.
  uint32_t json_length = 0;
  std::memcpy(&json_length, bytes.data() + 12, 4);
  std::string json = bytes.substr(20, json_length);
  const std::string bin = bytes.substr(20 + json_length + 8);
  const std::string from = R"("buffers":[{"byteLength":)";
  json.replace(json.find(from), from.size(), R"("buffers":[{"uri":"/etc/hostname","byteLength":)");
  auto e = read_glb_memory(glb(json, bin), "ext.glb");
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.status().message().find("which is not inside the model's folder"), std::string::npos)
      << e.status().message();
}

TEST(Gltf, AnImageViewPastItsBufferIsAnErrorNotAnOverread) {
  // tinygltf 2.7 would hand stb_image the bytes past the buffer (found by fuzzing).
  const fs::path dir = test::temp_dir("gltf_image_view");
  const std::string bytes = bytes_of(textured_glb(dir));
  uint32_t json_length = 0;
  std::memcpy(&json_length, bytes.data() + 12, 4);
  std::string json = bytes.substr(20, json_length);
  const std::string bin = bytes.substr(20 + json_length + 8);
  const size_t at = json.rfind("\"byteLength\":", json.find("\"buffers\""));  // the image's view
  ASSERT_NE(at, std::string::npos);
  json.insert(at + 13, "9");  // its length times ten and more
  auto n = read_glb_memory(glb(json, bin), "view.glb");
  ASSERT_FALSE(n.ok());
  EXPECT_NE(n.status().message().find("view.glb: image 0 lies outside its buffer"),
            std::string::npos)
      << n.status().message();
}

TEST(Gltf, ManifestAcceptsGlbAndDefaultsUpAxisToY) {
  const fs::path dir = test::temp_dir("gltf_manifest");
  textured_glb(dir);
  multi_node_gltf(dir);
  std::ofstream(dir / "m.toml")
      << "schema_version = 1\ncrs = \"EPSG:3006\"\n\n"
         "[[edit]]\nid = \"h\"\nkind = \"model\"\nsource = \"house.glb\"\nposition = [536900.0, "
         "6475000.0, 60.0]\n\n"
         "[[edit]]\nid = \"p\"\nkind = \"model\"\nsource = \"pair.gltf\"\nposition = [536900.0, "
         "6475000.0, 60.0]\nup_axis = \"z\"\n";
  Diagnostics d;
  Manifest m;
  ASSERT_TRUE(load_manifest((dir / "m.toml").string(), {}, d, m)) << d.render();
  ASSERT_EQ(m.edits.size(), 2u);
  EXPECT_EQ(std::get<ModelEdit>(m.edits[0].body).up_axis, UpAxis::kY);
  EXPECT_EQ(std::get<ModelEdit>(m.edits[1].body).up_axis, UpAxis::kZ);  // given: kept
}

}  // namespace
}  // namespace r3dm
