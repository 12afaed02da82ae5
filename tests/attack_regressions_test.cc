// Regressions from an adversarial pass over build, synth, fmt and inspect: each case once lost
// data, crashed, hung or published a broken dataset.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <osg/Geometry>
#include <osg/PagedLOD>
#include <osgDB/ReadFile>
#include <osgDB/WriteFile>

#include "runtime/output_dir.h"
#include "runtime/sha256.h"
#include "runtime/tile_io.h"
#include "tests/test_util.h"

namespace r3dm {
namespace {

namespace fs = std::filesystem;

const std::string kCli = R3DM_CLI;

const char* kPad = test::kPadManifest;

class Attack : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(test::temp_dir("attack"));
    ASSERT_TRUE(synth(test::small_options(*dir_ / "src")).ok());
    std::ofstream(*dir_ / "m.toml") << kPad;
  }
  static void TearDownTestSuite() { delete dir_; }
  static int cli(const std::string& args, std::string* log) {
    return test::cli_in(*dir_, args, log);
  }
  static fs::path copy_source(const std::string& name) {
    return test::fresh_copy(*dir_ / "src", *dir_ / name);
  }
  static fs::path* dir_;
};
fs::path* Attack::dir_ = nullptr;

TEST_F(Attack, DotDotAfterASymlinkNeverReplacesTheTextualFolder) {
  // L -> Q/sub, so L/../P is Q/P for the OS, and P must stay as it is.
  fs::create_directories(*dir_ / "P"), fs::create_directories(*dir_ / "Q" / "sub");
  std::ofstream(*dir_ / "P" / "notes.txt") << "precious";
  fs::create_directory_symlink(*dir_ / "Q" / "sub", *dir_ / "L");
  std::string log;
  EXPECT_EQ(cli("build -q m.toml --dataset src --out L/../P", &log), 0) << log;
  EXPECT_TRUE(fs::exists(*dir_ / "P" / "notes.txt"));
  EXPECT_TRUE(fs::exists(*dir_ / "Q" / "P" / "r3dm-edit.lock"));
  EXPECT_EQ(
      cli("synth -q --levels 2 --extent 536832 6475008 536960 6475136 --force --out L/../P2", &log),
      0)
      << log;
  EXPECT_TRUE(fs::exists(*dir_ / "Q" / "P2" / "dataset.xml"));
  EXPECT_TRUE(fs::exists(*dir_ / "P" / "notes.txt"));
}

// A manifest reached through a symlinked folder: its relative 'dataset' is where the operating
// system finds it (LINK/.. is the target's parent), as for every other path it names. (The
// suite shares one folder: names of its own.)
TEST_F(Attack, AManifestThroughASymlinkedFolderFindsItsDataset) {
  fs::create_directories(*dir_ / "linked-real" / "edits"),
      fs::create_directories(*dir_ / "far" / "deep");
  std::string text = kPad;
  text.insert(text.find('\n') + 1, "dataset = \"../../src\"\n");
  fs::create_directories(*dir_ / "linked-real" / "edits" / "sub");
  std::ofstream(*dir_ / "linked-real" / "edits" / "sub" / "f.toml") << text;
  fs::create_directory_symlink(*dir_ / "linked-real" / "edits", *dir_ / "far" / "deep" / "edits");
  fs::create_directory_symlink(*dir_ / "src", *dir_ / "linked-real" / "src");
  std::string log;
  EXPECT_EQ(cli("build -q far/deep/edits/sub/f.toml --out via-link", &log), 0) << log;
  EXPECT_EQ(cli("build -q linked-real/edits/sub/f.toml --out direct", &log), 0) << log;
  const std::set<std::string> except = {"r3dm-edit.explain.json", "r3dm-edit.lock"};
  EXPECT_EQ(test::sha_tree(*dir_ / "via-link", except), test::sha_tree(*dir_ / "direct", except));
}

TEST_F(Attack, ASymlinkedOutIsRefusedBeforeAnyWork) {
  std::string log;
  ASSERT_EQ(cli("build -q m.toml --dataset src --out real", &log), 0) << log;
  fs::create_directory_symlink(*dir_ / "real", *dir_ / "alias");
  EXPECT_EQ(cli("build -q m.toml --dataset src --out alias", &log), 1) << log;
  EXPECT_NE(log.find("is a symbolic link"), std::string::npos) << log;
}

TEST_F(Attack, TheSourceIsReadLocked) {
  // A build of `mid` holds its lock: a build reading `mid` does not read it half replaced.
  std::string log;
  ASSERT_EQ(cli("build -q m.toml --dataset src --out mid", &log), 0) << log;
  const int fd = ::open((*dir_ / ".mid.r3dm-lock").c_str(), O_RDWR);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX), 0);
  EXPECT_EQ(cli("build -q --no-wait m.toml --dataset mid --out chained", &log), 3) << log;
  EXPECT_NE(log.find("is building it now"), std::string::npos) << log;
  ::close(fd);
  EXPECT_EQ(cli("build -q --no-wait m.toml --dataset mid --out chained", &log), 0) << log;
}

TEST_F(Attack, HostileSourceFilesFailFastAndPublishNothing) {
  const std::string rel = "14/4194/map_14_4194_50586.osgb";
  struct Case {
    std::string what;
    std::function<void(const fs::path&)> make;
  };
  const std::string original = test::read_tree(*dir_ / "src").at(rel);
  std::vector<Case> cases = {
      {"FIFO", [&](const fs::path& f) { fs::remove(f), ::mkfifo(f.c_str(), 0644); }},
      {"3 GiB sparse file", [&](const fs::path& f) { fs::resize_file(f, uint64_t(3) << 30); }},
      {"texture header",
       [&](const fs::path& f) {
         // The 32 x 32 x 1 terrain texture's size, made 2^31 - 1 wide.
         std::string b = original;
         const std::string dims("\x20\0\0\0\x20\0\0\0\x01\0\0\0", 12);
         const size_t at = b.find(dims);
         ASSERT_NE(at, std::string::npos);
         b.replace(at, 4, std::string("\xff\xff\xff\x7f", 4));
         fs::remove(f);
         std::ofstream(f, std::ios::binary) << b;
       }},
  };
  // Valid OpenSceneGraph, but the tile's triangle list drawn as strips or quads: not a TIN
  // (once a heap overflow in the boundary pass).
  for (const GLenum mode : {GLenum(GL_TRIANGLE_STRIP), GLenum(GL_QUADS)})
    cases.push_back({"primitive mode " + std::to_string(mode), [mode](const fs::path& f) {
                       osg::ref_ptr<osg::Node> n = osgDB::readNodeFile(f.string());
                       ASSERT_TRUE(n);
                       struct V : osg::NodeVisitor {
                         explicit V(GLenum m) : osg::NodeVisitor(TRAVERSE_ALL_CHILDREN), mode(m) {}
                         void apply(osg::Geometry& g) override {
                           for (unsigned i = 0; i < g.getNumPrimitiveSets(); ++i)
                             g.getPrimitiveSet(i)->setMode(mode);
                         }
                         GLenum mode;
                       } v(mode);
                       n->accept(v);
                       fs::remove(f);
                       ASSERT_TRUE(osgDB::writeNodeFile(*n, f.string()));
                     }});
  for (const Case& c : cases) {
    const fs::path ds = copy_source("hostile");
    c.make(ds / rel);
    std::string log;
    fs::remove_all(*dir_ / "hostile-out");
    EXPECT_EQ(cli("build -q m.toml --dataset hostile --out hostile-out", &log), 1)
        << c.what << ": " << log;
    EXPECT_NE(log.find("map_14_4194_50586.osgb"), std::string::npos) << c.what << ": " << log;
    EXPECT_FALSE(fs::exists(*dir_ / "hostile-out")) << c.what;
    EXPECT_EQ(cli("inspect --check hostile", &log), 1) << c.what << ": " << log;
  }
}

// A rewritten file is a new file: a link a hostile source put in it must not be copied there,
// in the scene graph (what a viewer pages) or in the descriptor (what other tools follow).
TEST_F(Attack, ALinkOutOfTheDatasetInARewrittenFileIsRefused) {
  const std::string file = "13/2097/map_13_2097_25293", child = "../../14/4194/map_14_4194_50586";
  {
    const fs::path ds = copy_source("evil-plod");
    osg::ref_ptr<osg::Node> n = osgDB::readRefNodeFile((ds / (file + ".osgb")).string());
    auto* plod = dynamic_cast<osg::PagedLOD*>(n.get());
    ASSERT_TRUE(plod);
    bool found = false;
    for (unsigned i = 0; i < plod->getNumFileNames(); ++i)
      if (plod->getFileName(i) == child + ".osgb")
        plod->setFileName(i, "../../../../../tmp/evil.osgb"), found = true;
    ASSERT_TRUE(found);
    fs::remove(ds / (file + ".osgb"));
    ASSERT_TRUE(write_node(*n, ds / (file + ".osgb")).ok());
    std::string log;
    EXPECT_EQ(cli("build -q m.toml --dataset evil-plod --out evil-plod-out", &log), 1) << log;
    EXPECT_NE(log.find("PagedLOD link '../../../../../tmp/evil.osgb' is neither"),
              std::string::npos)
        << log;
    EXPECT_FALSE(fs::exists(*dir_ / "evil-plod-out"));
    EXPECT_EQ(cli("inspect --check evil-plod", &log), 1) << log;
  }
  {
    const fs::path ds = copy_source("evil-desc");
    const fs::path d = ds / (file + ".xml");
    std::ifstream in(d);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    in.close();
    const std::string link = "<link>" + child + ".osgb</link>";
    ASSERT_NE(text.find(link), std::string::npos);
    text.replace(text.find(link), link.size(), "<link>../../../../../tmp/evil.osgb</link>");
    fs::remove(d);
    std::ofstream(d) << text;
    std::string log;
    EXPECT_EQ(cli("build -q m.toml --dataset evil-desc --out evil-desc-out", &log), 1) << log;
    EXPECT_NE(log.find("<link>../../../../../tmp/evil.osgb</link>"), std::string::npos) << log;
    EXPECT_FALSE(fs::exists(*dir_ / "evil-desc-out"));
    EXPECT_EQ(cli("inspect --check evil-desc", &log), 1) << log;
    EXPECT_NE(log.find("is not its file at the dataset layout's path"), std::string::npos) << log;
  }
}

TEST_F(Attack, TransformsAndDescriptorsOffTheirAnchorAreCorrupt) {
  const fs::path ds = copy_source("moved");
  const fs::path d = ds / "14/4194/map_14_4194_50586.xml";
  std::ifstream in(d);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  text.replace(text.find("<name>map_14_4194_50586<"), 24, "<name>map_14_9999_50586<");
  fs::remove(d);
  std::ofstream(d) << text;
  std::string log;
  EXPECT_EQ(cli("build -q m.toml --dataset moved --out moved-out", &log), 1) << log;
  EXPECT_NE(log.find("the descriptor is corrupt"), std::string::npos) << log;
}

TEST_F(Attack, FmtInPlaceNeverWritesThroughALeftoverName) {
  std::ofstream(*dir_ / "victim.txt") << "victim";
  std::string messy = kPad;
  messy.replace(messy.find("height = 70.0"), 13, "height =   70.0");
  std::ofstream(*dir_ / "messy.toml") << messy;
  fs::create_symlink(*dir_ / "victim.txt", *dir_ / "messy.toml.r3dm-tmp");
  std::string log;
  EXPECT_EQ(cli("fmt -i messy.toml", &log), 0) << log;
  EXPECT_EQ(test::read_tree(*dir_).at("victim.txt"), "victim");
  EXPECT_FALSE(fs::is_symlink(*dir_ / "messy.toml"));
}

TEST_F(Attack, RecoveryRemovesOnlyWhatIsProvablyOurs) {
  std::string log;
  ASSERT_EQ(cli("build -q m.toml --dataset src --out rec", &log), 0) << log;
  fs::create_directories(*dir_ / ".rec.r3dm-old-1-abcdef12");
  std::ofstream(*dir_ / ".rec.r3dm-old-1-abcdef12" / "f") << "a user's";
  std::ofstream(*dir_ / ".rec.r3dm-journal")
      << "staging .rec.r3dm-staging-1-00000000\nold .rec.r3dm-old-1-abcdef12\n";
  EXPECT_EQ(cli("build -q m.toml --dataset src --out rec", &log), 0) << log;
  EXPECT_TRUE(fs::exists(*dir_ / ".rec.r3dm-old-1-abcdef12" / "f"))
      << "a folder without a build's files was deleted";
  EXPECT_FALSE(fs::exists(*dir_ / ".rec.r3dm-journal"));
}

TEST_F(Attack, AnOutNamedLikeAnotherOutsStagingKeepsItsOwn) {
  // OUT "a" must not take the staging folder of an OUT called "a.r3dm-staging-x" for its own.
  const fs::path theirs = *dir_ / ".a.r3dm-staging-x.r3dm-staging-1-abcdef12";
  fs::create_directories(theirs);
  std::ofstream(theirs / ".r3dm-staging") << "";
  auto d = OutputDir::open(*dir_ / "a", OutputDirOptions{});
  ASSERT_TRUE(d.ok()) << d.status().message();
  EXPECT_TRUE(fs::exists(theirs));
}

// A dataset.xml may declare up to 65536 sample cells a side; a coarse level then probes an edit
// at its sample grid, and a footprint over whole tiles held millions of grid cells per tile:
// six such edits ran for minutes. The probes are capped, so it takes about a second.
TEST_F(Attack, AFineDeclaredGridDoesNotMakeCoarseProbesUnbounded) {
  const fs::path src = copy_source("fine");
  std::ifstream in(src / "dataset.xml");
  std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t a = xml.find("<grid_cells>"), b = xml.find("</grid_cells>");
  ASSERT_NE(a, std::string::npos);
  xml.replace(a, b - a, "<grid_cells>65536");
  fs::remove(src / "dataset.xml");
  std::ofstream(src / "dataset.xml") << xml;
  std::ofstream m(*dir_ / "whole.toml");
  m << "schema_version = 1\ncrs = \"EPSG:3006+5613\"\n";
  for (int i = 0; i < 6; ++i)  // (unbounded, six took minutes; the CLI runs under timeout 30)
    m << "\n[[edit]]\nid = \"whole" << i << "\"\nkind = \"flatten\"\nheight = \"min\"\n"
      << "blend = 2.0\n\n[edit.footprint]\npolygon = [[536000, 6474000], [538000, 6474000], "
      << "[538000, 6476000], [536000, 6476000]]\n";
  m.close();
  std::string log;
  EXPECT_EQ(cli("build -q whole.toml --dataset fine --out fine-out -j2", &log), 0) << log;
  EXPECT_TRUE(fs::exists(*dir_ / "fine-out" / "r3dm-edit.lock"));
}

}  // namespace
}  // namespace r3dm
