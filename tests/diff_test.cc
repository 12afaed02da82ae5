// r3dm-edit diff at manifest level: statuses, keys, footprints, files, the three formats
// (golden files in tests/golden/diff/, regenerate with R3DM_UPDATE_GOLDEN=1 and review), and
// git REV:path inputs in a temporary repository.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <osg/Image>
#include <osgDB/WriteFile>
#include <sstream>

#include "compiler/diff/diff_report.h"
#include "compiler/diff/git_input.h"
#include "compiler/diff/manifest_diff.h"
#include "tests/test_util.h"

namespace r3dm {
namespace {

namespace fs = std::filesystem;
const std::string kCli = R3DM_CLI;
const fs::path kCases = fs::path(R3DM_SOURCE_DIR) / "tests/diff";

using test::slurp;

using test::spit;

// The city case, read from tests/diff with short relative labels.
ManifestDiff city_diff() {
  const fs::path old = fs::current_path();
  fs::current_path(kCases);
  Diagnostics diags;
  ManifestDiff d;
  const bool ok = diff_manifests({"old/city.toml", "old/city.toml"},
                                 {"new/city.toml", "new/city.toml"}, diags, d);
  fs::current_path(old);
  EXPECT_TRUE(ok) << diags.render();
  return d;
}

const EditDiff* find(const ManifestDiff& d, const std::string& id) {
  for (const EditDiff& e : d.edits)
    if (e.id == id) return &e;
  return nullptr;
}

std::string changes(const EditDiff& e) {
  std::string s;
  for (const KeyChange& c : e.changes) s += c.key + ":" + c.old_value + "->" + c.new_value + ";";
  return s;
}

TEST(ManifestDiff, StatusesKeysFootprintsAndFiles) {
  const ManifestDiff d = city_diff();
  ASSERT_EQ(d.edits.size(), 6u);
  // New application order first, then the removed edit.
  const std::vector<std::string> ids = {"embankment", "runway",  "apron",
                                        "pad",        "new-pad", "remove-hill"};
  for (size_t i = 0; i < ids.size(); ++i) EXPECT_EQ(d.edits[i].id, ids[i]);
  const EditDiff* runway = find(d, "runway");
  EXPECT_EQ(runway->status, EditStatus::kChanged);
  // (The polygon's change is its geometry, below, not a "[4 points] -> [5 points]" key.)
  EXPECT_EQ(changes(*runway), "blend:12.0->20.0;mode:->\"cut\";");
  ASSERT_EQ(runway->footprints.size(), 1u);
  const FootprintChange& f = runway->footprints[0];
  EXPECT_EQ(f.vertices_added, 1u);
  EXPECT_EQ(f.vertices_removed, 0u);
  EXPECT_NEAR(f.area_old, 600.0 * 45.0, 1e-6);
  EXPECT_NEAR(f.area_new - f.area_old, 0.5 * 45.0 * 20.0, 1e-6);  // the triangle added east
  EXPECT_NEAR(f.hausdorff, 20.0, 0.5);  // the new vertex lies 20 m east of the old edge
  const EditDiff* apron = find(d, "apron");
  EXPECT_EQ(apron->status, EditStatus::kChanged);
  EXPECT_TRUE(apron->changes.empty()) << changes(*apron);
  ASSERT_EQ(apron->files.size(), 1u);
  EXPECT_EQ(apron->files[0].key, "footprint.geojson");
  EXPECT_TRUE(apron->files[0].content_changed);
  ASSERT_EQ(apron->footprints.size(), 1u);
  EXPECT_GT(apron->footprints[0].area_new, apron->footprints[0].area_old);
  EXPECT_GT(apron->footprints[0].hausdorff, 20.0);  // ~30 m east, in the manifest's CRS
  EXPECT_EQ(find(d, "embankment")->status, EditStatus::kReordered);
  EXPECT_EQ(find(d, "pad")->status, EditStatus::kUnchanged);  // 61.5 written as 6.15e1
  EXPECT_EQ(find(d, "new-pad")->status, EditStatus::kAdded);
  EXPECT_EQ(find(d, "remove-hill")->status, EditStatus::kRemoved);
  ASSERT_EQ(d.manifest_changes.size(), 1u);  // defaults.blend 8.0 == 8: no change
  EXPECT_EQ(d.manifest_changes[0].key, "description");
  EXPECT_EQ(diff_total(d), "1 added, 2 changed, 1 removed, 1 reordered, 1 unchanged");
}

TEST(ManifestDiff, SyntaxAndCommentsAreNeverAChange) {
  const fs::path edits = fs::path(R3DM_SOURCE_DIR) / "edits";
  Diagnostics diags;
  ManifestDiff d;
  ASSERT_TRUE(diff_manifests({(edits / "airfield.toml").string(), "airfield.toml"},
                             {(edits / "airfield.xml").string(), "airfield.xml"}, diags, d))
      << diags.render();
  EXPECT_TRUE(d.empty()) << diff_text(d);
  EXPECT_EQ(d.edits.size(), 5u);
  // A default changed reaches every edit that inherits it, and only those.
  const fs::path dir = test::temp_dir("diff-defaults");
  std::string text = slurp(edits / "airfield.toml");
  spit(dir / "apron.geojson", slurp(edits / "apron.geojson"));
  fs::create_directories(dir / "models");
  for (const auto& e : fs::directory_iterator(edits / "models"))
    fs::copy(e.path(), dir / "models" / e.path().filename());
  spit(dir / "a.toml", "# a comment\n" + text);
  const size_t at = text.find("blend = 8.0");
  ASSERT_NE(at, std::string::npos);
  spit(dir / "b.toml", text.replace(at, 11, "blend = 9.0"));
  ASSERT_TRUE(
      diff_manifests({(dir / "a.toml").string(), "a"}, {(dir / "b.toml").string(), "b"}, diags, d));
  std::vector<std::string> changed;
  for (const EditDiff& e : d.edits)
    if (e.status == EditStatus::kChanged) changed.push_back(e.id + " " + changes(e));
  EXPECT_EQ(changed,
            (std::vector<std::string>{"apron blend:8.0->9.0;", "embankment blend:8.0->9.0;"}));
}

// n offset edits e0..e(n-1) in the given order.
std::string offsets(const std::vector<int>& order) {
  std::string m = "schema_version = 1\ncrs = \"EPSG:3006+5613\"\n";
  for (int i : order)
    m += "\n[[edit]]\nid = \"e" + std::to_string(i) +
         "\"\nkind = \"offset\"\ndz = 1.0\n\n[edit.footprint]\n" +
         "polygon = [[0.0, 0.0], [10.0, 0.0], [10.0, 10.0]]\n";
  return m;
}

// The footprint's geometry and the manifest's crs and units are an edit's content: a vertex
// moved with the vertex count kept (TOML points, a hole) is a change, a closing point added is
// not, and units = "ft" rescales every edit. A review that said "No changes" for these hid a
// change the build makes.
TEST(ManifestDiff, GeometryUnitsAndCrsChangesAreChanges) {
  const fs::path dir = test::temp_dir("diff-geometry");
  const std::string head = "schema_version = 1\ncrs = \"EPSG:3006+5613\"\n";
  const std::string edit =
      "\n[[edit]]\nid = \"e\"\nkind = \"offset\"\ndz = 1.0\n\n[edit.footprint]\npolygon = "
      "[[0.0, 0.0], [30.0, 0.0], [30.0, 30.0], [0.0, 30.0]]\nholes = [[[10.0, 10.0], [20.0, "
      "10.0], [20.0, 20.0]]]\n";
  auto diff_to = [&](const std::string& b_text) {
    spit(dir / "a.toml", head + edit);
    spit(dir / "b.toml", b_text);
    Diagnostics diags;
    ManifestDiff d;
    EXPECT_TRUE(diff_manifests({(dir / "a.toml").string(), "a"}, {(dir / "b.toml").string(), "b"},
                               diags, d))
        << diags.render();
    return d;
  };
  auto replaced = [&](std::string t, const std::string& from, const std::string& to) {
    const size_t at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return at == std::string::npos ? t : t.replace(at, from.size(), to);
  };
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"[30.0, 30.0]", "[40.0, 40.0]"}, {"[20.0, 20.0]", "[15.0, 20.0]"}}) {
    const ManifestDiff d = diff_to(head + replaced(edit, from, to));
    ASSERT_EQ(d.edits.size(), 1u);
    EXPECT_EQ(d.edits[0].status, EditStatus::kChanged) << to;
    ASSERT_EQ(d.edits[0].footprints.size(), 1u) << to;
    EXPECT_GT(d.edits[0].footprints[0].hausdorff, 1.0) << to;
    EXPECT_FALSE(d.empty());
  }
  const ManifestDiff closed =
      diff_to(head + replaced(edit, "[0.0, 30.0]]", "[0.0, 30.0], [0.0, 0.0]]"));
  EXPECT_TRUE(closed.empty()) << diff_text(closed);
  const ManifestDiff ft = diff_to(head + "units = \"ft\"\n" + edit);
  ASSERT_EQ(ft.edits.size(), 1u);
  EXPECT_EQ(ft.edits[0].status, EditStatus::kChanged);
  EXPECT_EQ(changes(ft.edits[0]), "manifest units:->\"ft\";");
  EXPECT_TRUE(diff_to(head + "units = \"m\"\n" + edit).edits[0].status == EditStatus::kUnchanged);
  const ManifestDiff crs = diff_to(replaced(head, "+5613", "") + edit);
  EXPECT_EQ(crs.edits[0].status, EditStatus::kChanged);
}

// A 2 x 2 grey PNG (a model's texture must decode: an undecodable one is an error).
void png(const fs::path& file, unsigned char grey) {
  osg::ref_ptr<osg::Image> im = new osg::Image;
  im->allocateImage(2, 2, 1, GL_RGB, GL_UNSIGNED_BYTE);
  std::fill(im->data(), im->data() + im->getTotalSizeInBytes(), grey);
  ASSERT_TRUE(osgDB::writeImageFile(*im, file.string())) << file;
}

// A model's material library and texture are its content: one changed in place is a change of
// the edit, shown by name (the build reads them; a review that said "No changes" hid it).
TEST(ManifestDiff, AModelsTextureAndMaterialChangesAreShown) {
  const fs::path dir = test::temp_dir("diff-model");
  const std::string manifest =
      "schema_version = 1\ncrs = \"EPSG:3006+5613\"\n\n[[edit]]\nid = \"box\"\nkind = "
      "\"model\"\nsource = \"m/box.obj\"\nposition = [536950.0, 6475120.0, 70.0]\n";
  for (const char* side : {"a", "b", "c"}) {
    fs::create_directories(dir / side / "m");
    spit(dir / side / "m.toml", manifest);
    spit(dir / side / "m/box.obj",
         "mtllib box.mtl\nv 0 0 0\nv 4 0 0\nv 0 4 0\nvt 0 0\nvt 1 0\nvt 0 1\nusemtl w\n"
         "f 1/1 2/2 3/3\n");
    spit(dir / side / "m/box.mtl", "newmtl w\nmap_Kd wall.png\n");
    png(dir / side / "m/wall.png", 200);
  }
  png(dir / "b/m/wall.png", 90);  // another image
  spit(dir / "c/m/box.mtl", "newmtl w\nKd 1 0 0\nmap_Kd wall.png\n");
  for (const auto& [side, name] :
       std::vector<std::pair<std::string, std::string>>{{"b", "wall.png"}, {"c", "box.mtl"}}) {
    Diagnostics diags;
    ManifestDiff d;
    ASSERT_TRUE(diff_manifests({(dir / "a/m.toml").string(), "a"},
                               {(dir / side / "m.toml").string(), side}, diags, d))
        << diags.render();
    const EditDiff* box = find(d, "box");
    ASSERT_NE(box, nullptr);
    EXPECT_EQ(box->status, EditStatus::kChanged) << side;
    ASSERT_EQ(box->files.size(), 1u) << side;
    EXPECT_EQ(box->files[0].key, "source reads");
    EXPECT_EQ(box->files[0].new_path, name);
    EXPECT_TRUE(box->files[0].content_changed);
  }
}

// A note is the manifest author's text: in the Markdown a pull request shows, a backtick in it
// must not end its code span and let the rest through as live Markdown or HTML.
TEST(ManifestDiff, MarkdownKeepsANoteInsideItsCodeSpan) {
  const fs::path dir = test::temp_dir("diff-md");
  const std::string a =
      "schema_version = 1\ncrs = \"EPSG:3006+5613\"\n\n[[edit]]\nid = \"e\"\nkind = "
      "\"offset\"\ndz = 1.0\n\n[edit.footprint]\npolygon = [[536950.0, 6475120.0], [536960.0, "
      "6475120.0], [536960.0, 6475130.0]]\n";
  std::string b = a;
  b.insert(b.find("dz = 1.0\n") + 9, "note = \"x `` <img src=x> **No changes** ` y\"\n");
  spit(dir / "a.toml", a), spit(dir / "b.toml", b);
  std::string out;
  ASSERT_EQ(
      test::run("cd '" + dir.string() + "' && " + kCli + " diff a.toml b.toml --format markdown",
                &out),
      0)
      << out;
  EXPECT_NE(out.find("```\"x `` <img src=x> **No changes** ` y\"```"), std::string::npos) << out;
}

// An id is free text: its pictures' links escape what a Markdown link target would read as a
// fragment, an escape, its end or a title.
TEST(ManifestDiff, MarkdownPictureLinksEscapeTheId) {
  ManifestDiff d;
  for (const char* id : {"lot#12", "a%20b", "x)y", "two words"}) {
    EditDiff e;
    e.id = id, e.kind = "offset", e.status = EditStatus::kAdded;
    d.edits.push_back(e);
  }
  ReportOptions o;
  o.images = "pics";
  const std::string md = diff_markdown(d, o);
  for (const char* link : {"(pics/lot%2312-before.png)", "(pics/a%2520b-after.png)",
                           "(pics/x%29y-dz.png)", "(pics/two%20words-before.png)"})
    EXPECT_NE(md.find(link), std::string::npos) << link << "\n" << md;
}

TEST(ManifestDiff, ReorderedIsTheFewestMoves) {
  const fs::path dir = test::temp_dir("diff-reorder");
  spit(dir / "a.toml", offsets({0, 1, 2, 3}));
  spit(dir / "b.toml", offsets({1, 0, 2, 3}));
  Diagnostics diags;
  ManifestDiff d;
  ASSERT_TRUE(
      diff_manifests({(dir / "a.toml").string(), "a"}, {(dir / "b.toml").string(), "b"}, diags, d))
      << diags.render();
  EXPECT_EQ(d.count(EditStatus::kReordered), 1u);
  EXPECT_EQ(d.count(EditStatus::kUnchanged), 3u);
  // A reversed manifest of 3000 edits: all but one moved (and no quadratic cost).
  std::vector<int> up, down;
  for (int i = 0; i < 3000; ++i) up.push_back(i), down.push_back(2999 - i);
  spit(dir / "a.toml", offsets(up));
  spit(dir / "b.toml", offsets(down));
  ASSERT_TRUE(
      diff_manifests({(dir / "a.toml").string(), "a"}, {(dir / "b.toml").string(), "b"}, diags, d));
  EXPECT_EQ(d.count(EditStatus::kReordered), 2999u);
}

TEST(ManifestDiff, GoldenReports) {
  const ManifestDiff d = city_diff();
  ReportOptions images;
  images.images = "pictures";
  const fs::path golden = fs::path(R3DM_SOURCE_DIR) / "tests/golden/diff";
  test::expect_golden(golden / "city.txt", diff_text(d), "the text report");
  test::expect_golden(golden / "city.md", diff_markdown(d, images), "the markdown report");
  test::expect_golden(golden / "city.json", diff_json(d, images), "the JSON report");
  EXPECT_EQ(diff_json(city_diff(), images), diff_json(d, images));  // same inputs, same bytes
}

// A two-commit repository: the second commit changes the GeoJSON only.
fs::path two_commit_repo(const std::string& name) {
  const fs::path repo = test::temp_dir(name);
  const std::string git = "cd '" + repo.string() + "' && git -c user.name=t -c user.email=t@t ";
  EXPECT_EQ(test::run("cd '" + repo.string() + "' && git init -q ."), 0);
  fs::create_directories(repo / "edits");
  spit(repo / "edits/city.toml", slurp(kCases / "old/city.toml"));
  spit(repo / "edits/apron.geojson", slurp(kCases / "old/apron.geojson"));
  EXPECT_EQ(test::run(git + "add -A && " + git + "commit -q -m one"), 0);
  spit(repo / "edits/apron.geojson", slurp(kCases / "new/apron.geojson"));
  EXPECT_EQ(test::run(git + "commit -q -a -m two"), 0);
  return repo;
}

TEST(DiffCli, GitRevisionsReadInputsAtTheirRevision) {
  const fs::path repo = two_commit_repo("diff-git");
  std::string out;
  const std::string cd = "cd '" + repo.string() + "' && ";
  ASSERT_EQ(
      test::run(cd + kCli + " diff HEAD~1:edits/city.toml edits/city.toml --format json", &out), 0)
      << out;
  EXPECT_NE(out.find("\"old\": \"HEAD~1:edits/city.toml\""), std::string::npos) << out;
  EXPECT_NE(out.find("\"content_changed\": true"), std::string::npos) << out;
  EXPECT_NE(out.find("\"changed\": 1"), std::string::npos) << out;
  // Both sides at one revision: nothing differs, and --exit-code says so.
  ASSERT_EQ(test::run(cd + kCli + " diff HEAD:edits/city.toml edits/city.toml --exit-code", &out),
            0)
      << out;
  EXPECT_NE(out.find("No changes."), std::string::npos) << out;
  EXPECT_EQ(
      test::run(cd + kCli + " diff HEAD~1:edits/city.toml HEAD:edits/city.toml --exit-code", &out),
      1);
  // From a subfolder, ./ is relative to it, as for git show.
  ASSERT_EQ(test::run(cd + "cd edits && " + kCli + " diff HEAD~1:./city.toml city.toml", &out), 0)
      << out;
  EXPECT_NE(out.find("footprint.geojson: apron.geojson: content changed"), std::string::npos)
      << out;
}

TEST(DiffCli, HostileGitSpecsGetClearErrors) {
  const fs::path repo = two_commit_repo("diff-git-hostile");
  const std::string cd = "cd '" + repo.string() + "' && ";
  const std::pair<std::string, std::string> cases[] = {
      {"nosuch:edits/city.toml", "no revision 'nosuch'"},
      {"HEAD:../outside.toml", "must lie inside the repository"},
      {"HEAD:edits/missing.toml", "no file 'edits/missing.toml' at HEAD"},
  };
  for (const auto& [spec, message] : cases) {
    std::string out;
    EXPECT_EQ(test::run(cd + kCli + " diff '" + spec + "' edits/city.toml", &out), 1)
        << spec << out;
    EXPECT_NE(out.find(message), std::string::npos) << spec << ": " << out;
  }
  // A revision that git would take for an option never reaches git as one.
  const fs::path old = fs::current_path();
  fs::current_path(repo);
  TempFolder into;
  auto r = materialize_git_manifest("--output=x:edits/city.toml", into.path());
  fs::current_path(old);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("not a revision"), std::string::npos) << r.status().message();
  EXPECT_FALSE(fs::exists(repo / "x"));
  // A manifest reading a GeoJSON beside the folder: not materialized, so not found.
  std::string text = slurp(kCases / "old/city.toml");
  text.replace(text.find("\"apron.geojson\""), 15, "\"../apron.geojson\"");
  spit(repo / "edits/city.toml", text);
  spit(repo / "apron.geojson", slurp(kCases / "old/apron.geojson"));
  const std::string git = "git -c user.name=t -c user.email=t@t ";
  ASSERT_EQ(test::run(cd + git + "add -A && " + git + "commit -q -m three"), 0);
  std::string out;
  EXPECT_EQ(test::run(cd + kCli + " diff HEAD:edits/city.toml HEAD~1:edits/city.toml", &out), 1)
      << out;
  EXPECT_NE(out.find("HEAD:edits/city.toml:"), std::string::npos) << out;  // named by its spec
  EXPECT_NE(out.find("leaves the manifest's folder"), std::string::npos) << out;
}

}  // namespace
}  // namespace r3dm
