#include "runtime/ply_check.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "runtime/model_io.h"

namespace r3dm {
namespace {

namespace fs = std::filesystem;

const char kHeader[] =
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
    "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
const char kVertices[] = "0 0 0\n1 0 0\n0 1 0\n";

std::string message(const std::string& bytes) {
  const Status s = check_ply_text(bytes, "m.ply");
  return s.ok() ? "ok" : s.message();
}

bool has(const std::string& got, const std::string& part) {
  return got.find(part) != std::string::npos;
}

// A binary triangle: three float vertices, one face of uchar count and int indices.
std::string binary(bool little, int last_index, unsigned corners = 3) {
  std::string out = std::string("ply\nformat ") +
                    (little ? "binary_little_endian" : "binary_big_endian") +
                    " 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float "
                    "z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  auto put = [&](const void* p, size_t n) {
    const char* c = static_cast<const char*>(p);
    for (size_t i = 0; i < n; ++i) out += little ? c[i] : c[n - 1 - i];
  };
  const float v[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  for (float f : v) put(&f, 4);
  out += char(corners);
  for (int i : {0, 1, last_index}) put(&i, 4);
  return out;
}

TEST(PlyCheck, AcceptsAsciiAndBothBinaryOrders) {
  EXPECT_EQ(message(std::string(kHeader) + kVertices + "3 0 1 2\n"), "ok");
  EXPECT_EQ(message(std::string(kHeader) + "0 0 0\r\n1 0 0\r\n0 1 0\r\n3 0 1 2\r\n"), "ok");
  EXPECT_EQ(message(binary(true, 2)), "ok");
  EXPECT_EQ(message(binary(false, 2)), "ok");
}

TEST(PlyCheck, RefusesFaceIndicesOutsideTheVertices) {
  EXPECT_EQ(message(std::string(kHeader) + kVertices + "3 0 1 99999999\n"),
            "m.ply:13: element 'face' entry 0, 'vertex_indices': vertex index 99999999 is out of "
            "range (3 vertices)");
  EXPECT_TRUE(has(message(std::string(kHeader) + kVertices + "3 0 1 -1\n"), "vertex index -1"));
  const std::string le = message(binary(true, 3));
  EXPECT_TRUE(has(le, "m.ply: byte ")) << le;
  EXPECT_TRUE(has(le, "vertex index 3 is out of range (3 vertices)")) << le;
  EXPECT_TRUE(has(message(binary(false, -7)), "vertex index -7")) << message(binary(false, -7));
}

TEST(PlyCheck, RefusesListsAndCountsTheFileCannotHold) {
  std::string big = kHeader;
  big.replace(big.find("uchar int"), 9, "uint int");
  EXPECT_TRUE(has(message(big + kVertices + "4000000000 0 1 2\n"), "list 'vertex_indices' of "))
      << message(big + kVertices + "4000000000 0 1 2\n");
  // Binary: a list of 200 corners where 12 bytes are left.
  EXPECT_TRUE(has(message(binary(true, 2, 200)), "claims 200 items"));
  std::string lie = kHeader;
  lie.replace(lie.find("vertex 3"), 8, "vertex 4000000000");
  EXPECT_TRUE(has(message(lie + kVertices + "3 0 1 2\n"), "more than 2147483647"));
  lie = kHeader;
  lie.replace(lie.find("face 1"), 6, "face 2");
  EXPECT_TRUE(has(message(lie + kVertices + "3 0 1 2\n"), "the file ends in element 'face'"));
  const std::string cut = binary(true, 2);
  EXPECT_TRUE(has(message(cut.substr(0, cut.size() - 13)), "the file ends in element 'face'"));
  EXPECT_TRUE(has(message(cut.substr(0, cut.size() - 2)), "claims 3 items"));
}

TEST(PlyCheck, RefusesVerticesThatAreNotFiniteFloats) {
  for (const char* v : {"nan 0 0\n", "0 inf 0\n", "0 0 1e39\n", "0 0 1e308\n", "0 0 1e999\n"}) {
    const std::string got = message(std::string(kHeader) + v + "1 0 0\n0 1 0\n3 0 1 2\n");
    EXPECT_TRUE(has(got, "is not a finite float")) << v << got;
  }
  std::string d = kHeader;
  d.replace(d.find("float z"), 7, "double z");
  EXPECT_TRUE(has(message(d + "0 0 1e300\n1 0 0\n0 1 0\n3 0 1 2\n"), "not a finite float"));
}

TEST(PlyCheck, RefusesEntriesThePluginWouldMisread) {
  // A missing word: osgdb_ply would read past the words of the line.
  EXPECT_TRUE(has(message(std::string(kHeader) + "0 0\n1 0 0\n0 1 0\n3 0 1 2\n"), "fewer words"));
  EXPECT_TRUE(has(message(std::string(kHeader) + kVertices + "3 0 1 2 7\n"), "5 words"));
  EXPECT_TRUE(
      has(message(std::string(kHeader) + "0 0 0\n\n1 0 0\n0 1 0\n3 0 1 2\n"), "fewer words"));
  EXPECT_TRUE(
      has(message(std::string(kHeader) + "0 0 x\n1 0 0\n0 1 0\n3 0 1 2\n"), "'x' is not a number"));
  // Types the plugin does not know, an element it skips before the ones it reads.
  std::string t = kHeader;
  t.replace(t.find("float x"), 7, "int16 x");
  EXPECT_TRUE(has(message(t + kVertices + "3 0 1 2\n"), "unknown property type 'int16'"));
  std::string skipped = kHeader;
  skipped.insert(skipped.find("element vertex"), "element material 1\nproperty uchar red\n");
  EXPECT_TRUE(has(message(skipped + "9\n" + kVertices + "3 0 1 2\n"),
                  "element 'material' comes before vertex or face"));
  std::string noz = kHeader;
  noz.replace(noz.find("property float z\n"), 17, "");
  EXPECT_TRUE(has(message(noz + "0 0\n1 0\n0 1\n3 0 1 2\n"), "has no property 'z'"));
  EXPECT_TRUE(has(message("solid x\n"), "not a PLY file"));
  EXPECT_TRUE(has(message("ply\nformat ascii 1.0\nelement vertex 1\n"), "no 'end_header'"));
}

// The crash the check exists for: osgdb_ply (and the SmoothingVisitor it runs) index vertices
// with the face indices as written. read_model must refuse the file before the plugin sees it.
TEST(PlyCheck, ReadModelRefusesABadIndexInsteadOfCrashing) {
  const fs::path dir = fs::temp_directory_path() / "r3dm_ply_check_test";
  fs::create_directories(dir);
  const fs::path f = dir / "badidx.ply";
  std::ofstream(f, std::ios::binary) << kHeader << kVertices << "3 0 1 99999999\n";
  auto n = read_model(f.string());
  ASSERT_FALSE(n.ok());
  EXPECT_TRUE(has(n.status().message(), "vertex index 99999999 is out of range"))
      << n.status().message();
  std::ofstream(f, std::ios::binary) << kHeader << kVertices << "3 0 1 2\n";
  auto ok = read_model(f.string());
  ASSERT_TRUE(ok.ok()) << ok.status().message();
  fs::remove_all(dir);
}

}  // namespace
}  // namespace r3dm
