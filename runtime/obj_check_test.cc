#include "runtime/obj_check.h"

#include <gtest/gtest.h>

#include <fstream>

#include "runtime/input_file.h"

namespace r3dm {
namespace {

namespace fs = std::filesystem;

const char kTriangle[] = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";

Status check(const std::string& text, ObjProblem* where = nullptr) {
  return check_obj_text(text, "m.obj", fs::temp_directory_path(), ObjCheckOptions{}, where);
}

TEST(ObjCheck, AcceptsValidFaces) {
  EXPECT_TRUE(check(std::string(kTriangle) + "f 1 2 3\nf -3 -2 -1\n").ok());
  EXPECT_TRUE(check(std::string(kTriangle) + "vt 0 0\nvn 0 0 1\nf 1/1/1 2/1/1 3//1\n").ok());
  EXPECT_TRUE(check("# only a comment\n\n").ok());
}

TEST(ObjCheck, RefusesIndicesPastTheVertices) {
  ObjProblem where;
  const Status s = check(std::string(kTriangle) + "f 1 2 99999999\n", &where);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(where.line, 4);
  EXPECT_EQ(where.col, 7);
  EXPECT_EQ(s.message(),
            "m.obj:4:7: vertex index 99999999 is out of range (3 vertices defined so far)");
}

TEST(ObjCheck, RefusesNegativeIndicesBeforeTheStart) {
  const Status s = check(std::string(kTriangle) + "f -1 -2 -999999\n");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("m.obj:4:9: vertex index -999999"), std::string::npos) << s.message();
}

TEST(ObjCheck, RefusesZeroTextureAndNormalIndicesOutOfRange) {
  EXPECT_NE(check(std::string(kTriangle) + "f 0 1 2\n").message().find("index 0 is invalid"),
            std::string::npos);
  EXPECT_NE(check(std::string(kTriangle) + "f 1/1 2/1 3/1\n")
                .message()
                .find("texture coordinate index 1"),
            std::string::npos);
  EXPECT_NE(check(std::string(kTriangle) + "f 1//2 2//2 3//2\n").message().find("normal index 2"),
            std::string::npos);
}

TEST(ObjCheck, RefusesFacesUsingLaterVerticesAndShortFaces) {
  EXPECT_FALSE(check("v 0 0 0\nv 1 0 0\nf 1 2 3\nv 0 1 0\n").ok());
  EXPECT_NE(check(std::string(kTriangle) + "f 1 2\n").message().find("at least 3"),
            std::string::npos);
}

TEST(ObjCheck, RefusesNonNumbers) {
  EXPECT_NE(check("v 0 nan 0\n").message().find("'nan' is not a finite number"), std::string::npos);
  EXPECT_NE(check("v 0 1e999 0\n").message().find("not a finite number"), std::string::npos);
  EXPECT_NE(check(std::string(kTriangle) + "f 1 2 x\n").message().find("'x' is not an integer"),
            std::string::npos);
  EXPECT_NE(check(std::string(kTriangle) + "f 1 2 3.5\n").message().find("not an integer"),
            std::string::npos);
}

TEST(ObjCheck, MaterialLibrariesAndTexturesStayInsideTheRoot) {
  const fs::path root = real_path(fs::temp_directory_path()) / "obj_check_test";
  fs::remove_all(root);
  fs::create_directories(root / "in");
  std::ofstream(root / "in/ok.mtl") << "newmtl a\nmap_Kd tex.png\n";
  std::ofstream(root / "in/bad.mtl") << "newmtl a\nmap_Kd -s 1 1 1 /etc/passwd\n";
  std::ofstream(root / "in/tex.png") << "png";
  std::ofstream(root / "out.mtl") << "newmtl a\n";
  const ObjCheckOptions contained{root / "in"};
  const std::string tri(kTriangle);
  EXPECT_TRUE(check_obj_text("mtllib ok.mtl\n" + tri, "m.obj", root / "in", contained).ok());
  std::vector<fs::path> named;
  EXPECT_TRUE(
      check_obj_text("mtllib ok.mtl\n" + tri, "m.obj", root / "in", {root / "in", &named}).ok());
  EXPECT_EQ(named, (std::vector<fs::path>{root / "in/ok.mtl", root / "in/tex.png"}));
  const Status outside =
      check_obj_text("mtllib ../out.mtl\n" + tri, "m.obj", root / "in", contained);
  ASSERT_FALSE(outside.ok());
  EXPECT_NE(outside.message().find("m.obj:1:8: material library '../out.mtl' resolves to " +
                                   (root / "out.mtl").string() + ", outside"),
            std::string::npos)
      << outside.message();
  ObjProblem where;
  const Status tex =
      check_obj_text("mtllib bad.mtl\n" + tri, "m.obj", root / "in", contained, &where);
  ASSERT_FALSE(tex.ok());
  EXPECT_EQ(where.file, (root / "in/bad.mtl").string());
  EXPECT_EQ(where.line, 2);
  EXPECT_NE(tex.message().find("texture '/etc/passwd' resolves to /etc/passwd"), std::string::npos);
  // Without a root (--allow-outside-paths) the same files pass.
  EXPECT_TRUE(check_obj_text("mtllib ../out.mtl\n" + tri, "m.obj", root / "in", {}).ok());
  fs::remove_all(root);
}

// A model drawn without the material or texture its author gave it is not the model: both must
// be there, the texture where osgdb_obj looks for it (beside the OBJ, also when the material
// library is elsewhere).
TEST(ObjCheck, MaterialLibrariesAndTexturesMustExist) {
  const fs::path root = real_path(fs::temp_directory_path()) / "obj_check_exist_test";
  fs::remove_all(root);
  fs::create_directories(root / "in/mat");
  std::ofstream(root / "in/mat/x.mtl") << "newmtl a\nmap_Kd t.png\n";
  std::ofstream(root / "in/mat/t.png") << "png";
  const std::string tri(kTriangle);
  const Status lib = check_obj_text("mtllib gone.mtl\n" + tri, "m.obj", root / "in", {root});
  EXPECT_NE(
      lib.message().find("m.obj:1:8: material library 'gone.mtl' does not exist (looked for " +
                         (root / "in/gone.mtl").string() + ")"),
      std::string::npos)
      << lib.message();
  // t.png lies beside the material library, not beside the OBJ: osgdb_obj would not find it.
  const Status tex = check_obj_text("mtllib mat/x.mtl\n" + tri, "m.obj", root / "in", {root});
  EXPECT_NE(tex.message().find("x.mtl:2:8: texture 't.png' does not exist (looked for " +
                               (root / "in/t.png").string() + ")"),
            std::string::npos)
      << tex.message();
  std::ofstream(root / "in/t.png") << "png";
  EXPECT_TRUE(check_obj_text("mtllib mat/x.mtl\n" + tri, "m.obj", root / "in", {root}).ok());
  // Names with spaces, as exporters write them: a material library read as the rest of the line
  // (as osgdb_obj reads it), a texture as the longest tail after the map's options.
  std::ofstream(root / "in/my mat.mtl") << "newmtl a\nmap_Kd -s 1 1 1 wall paint.png\n";
  std::ofstream(root / "in/wall paint.png") << "png";
  std::vector<fs::path> named;
  EXPECT_TRUE(
      check_obj_text("mtllib my mat.mtl\n" + tri, "m.obj", root / "in", {root, &named}).ok());
  EXPECT_EQ(named, (std::vector<fs::path>{root / "in/my mat.mtl", root / "in/wall paint.png"}));
  fs::remove_all(root);
}

TEST(InputFile, RefusesDirectoriesDevicesAndBigFiles) {
  EXPECT_EQ(check_input_file("/", InputKind::kManifest).message(), "/: is a directory");
  EXPECT_EQ(check_input_file("/dev/zero", InputKind::kModel).message(),
            "/dev/zero: is not a regular file (a character device)");
  const fs::path f = fs::temp_directory_path() / "input_file_test.toml";
  std::ofstream(f) << std::string(2 << 20, 'x');
  EXPECT_TRUE(check_input_file(f.string(), InputKind::kManifest).ok());
  setenv("R3DM_MAX_MANIFEST_MIB", "1", 1);
  const Status big = check_input_file(f.string(), InputKind::kManifest);
  unsetenv("R3DM_MAX_MANIFEST_MIB");
  EXPECT_NE(big.message().find("over the 1 MiB limit for manifests (set R3DM_MAX_MANIFEST_MIB"),
            std::string::npos)
      << big.message();
  fs::remove(f);
}

}  // namespace
}  // namespace r3dm
