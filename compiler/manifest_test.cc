#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "compiler/edits/edit_kind.h"
#include "compiler/footprint.h"
#include "compiler/schema_gen.h"
#include "compiler/toml_reader.h"
#include "compiler/validate.h"
#include "compiler/writer.h"
#include "compiler/xml_reader.h"
#include "tests/test_util.h"

namespace r3dm {
namespace {

namespace fs = std::filesystem;

const fs::path kEdits = fs::path(R3DM_SOURCE_DIR) / "edits";

using test::slurp;

std::vector<fs::path> examples(const std::string& ext) {
  std::vector<fs::path> v;
  for (const auto& e : fs::directory_iterator(kEdits))
    if (e.path().extension() == ext) v.push_back(e.path());
  std::sort(v.begin(), v.end());
  return v;
}

SyntaxTree parse_ok(const std::string& path) {
  Diagnostics d;
  Manifest m;
  SyntaxTree t;
  EXPECT_TRUE(load_manifest(path, ValidateOptions{}, d, m, &t)) << d.render();
  return t;
}

// Parses text given in one syntax, as if it were a file beside the examples.
SyntaxTree parse_text(const std::string& text, const std::string& name) {
  const fs::path p = kEdits / name;
  auto src = std::make_shared<SourceFile>();
  src->path = p.string();
  src->text = text;
  Diagnostics d;
  SyntaxTree t;
  const bool ok = name.ends_with(".xml") ? read_xml(src, t, d) : read_toml(src, t, d);
  EXPECT_TRUE(ok) << d.render();
  validate(t, ValidateOptions{}, d);
  EXPECT_FALSE(d.has_errors()) << d.render();
  return t;
}

TEST(Examples, AreValidAndCanonical) {
  ASSERT_GE(examples(".toml").size(), 4u);
  for (const fs::path& p : examples(".toml"))
    EXPECT_EQ(write_toml(parse_ok(p)), slurp(p)) << p << " is not canonical";
  for (const fs::path& p : examples(".xml"))
    EXPECT_EQ(write_xml(parse_ok(p)), slurp(p)) << p << " is not canonical";
}

TEST(Examples, RoundTripLosslesslyBetweenSyntaxes) {
  for (const fs::path& p : examples(".toml")) {
    const SyntaxTree t = parse_ok(p);
    const std::string xml = write_xml(t);
    EXPECT_EQ(xml, slurp(fs::path(p).replace_extension(".xml"))) << p;
    EXPECT_EQ(write_toml(parse_text(xml, "rt.xml")), slurp(p))
        << p << ": toml -> xml -> toml differs";
  }
  for (const fs::path& p : examples(".xml")) {
    const std::string toml = write_toml(parse_ok(p));
    EXPECT_EQ(write_xml(parse_text(toml, "rt.toml")), slurp(p))
        << p << ": xml -> toml -> xml differs";
  }
}

TEST(Examples, BothSyntaxesGiveTheSameModel) {
  for (const fs::path& p : examples(".toml")) {
    Diagnostics d1, d2;
    Manifest a, b;
    ASSERT_TRUE(load_manifest(p, {}, d1, a));
    ASSERT_TRUE(load_manifest(fs::path(p).replace_extension(".xml"), {}, d2, b));
    ASSERT_EQ(a.edits.size(), b.edits.size());
    for (size_t i = 0; i < a.edits.size(); ++i) {
      EXPECT_EQ(a.edits[i].id, b.edits[i].id);
      EXPECT_STREQ(a.edits[i].kind(), b.edits[i].kind());
      if (const auto* fa = a.edits[i].as<FlattenEdit>()) {
        const auto* fb = b.edits[i].as<FlattenEdit>();
        ASSERT_NE(fb, nullptr);
        EXPECT_EQ(fa->footprint.polygons.size(), fb->footprint.polygons.size());
        EXPECT_EQ(fa->blend, fb->blend);
      }
      if (const auto* ma = a.edits[i].as<ModelEdit>()) {
        const auto* mb = b.edits[i].as<ModelEdit>();
        ASSERT_NE(mb, nullptr);
        EXPECT_EQ(ma->position, mb->position);
      }
    }
  }
}

TEST(Schemas, CommittedFilesMatchTheDeclarations) {
  const fs::path s = fs::path(R3DM_SOURCE_DIR) / "schemas";
  EXPECT_EQ(slurp(s / "manifest.schema.json"), manifest_json_schema())
      << "run: r3dm-edit schema --json > schemas/manifest.schema.json";
  EXPECT_EQ(slurp(s / "manifest.xsd"), manifest_xsd())
      << "run: r3dm-edit schema --xsd > schemas/manifest.xsd";
}

TEST(Schemas, XmlExamplesValidateWithXmllint) {
  std::string files, out;
  for (const fs::path& p : examples(".xml")) files += " " + p.string();
  EXPECT_EQ(test::run("xmllint --noout --schema " + std::string(R3DM_SOURCE_DIR) +
                          "/schemas/manifest.xsd" + files,
                      &out),
            0)
      << out;
}

TEST(Schemas, TomlExamplesValidateAgainstTheJsonSchema) {
  std::string files, out;
  for (const fs::path& p : examples(".toml")) files += " " + p.string();
  const std::string src = R3DM_SOURCE_DIR;
  // Debian's python3-jsonschema is installed by ./dev; a pyenv python may shadow /usr/bin/python3.
  const std::string py =
      "$(python3 -c 'import jsonschema' 2>/dev/null && echo python3 || echo /usr/bin/python3)";
  EXPECT_EQ(test::run(py + " " + src + "/tests/check_json_schema.py " + src +
                          "/schemas/manifest.schema.json" + files,
                      &out),
            0)
      << out;
  EXPECT_NE(out.find("airfield.toml ok"), std::string::npos) << out;
}

TEST(Validate, UnitsDefaultsOrderAndOrientation) {
  const SyntaxTree t =
      parse_text(R"(schema_version = 1
crs = "EPSG:3006"
units = "ft"

[defaults]
blend = 10.0
mode = "cut"

[[edit]]
id = "late"
kind = "offset"
order = 5
dz = 1.0

[edit.footprint]
polygon = [[0.0, 0.0], [0.0, 100.0], [100.0, 100.0], [100.0, 0.0], [0.0, 0.0]]
holes = [[[10.0, 10.0], [20.0, 10.0], [20.0, 20.0], [10.0, 20.0]]]

[[edit]]
id = "early"
kind = "flatten"
height = 100.0
blend = 2.0
)"
                 "\n[edit.footprint]\nwkt = \"POLYGON ((0 0, 10 0, 10 10, 0 0))\"\n",
                 "units.toml");
  Diagnostics d;
  const Manifest m = validate(t, {}, d);
  ASSERT_FALSE(d.has_errors()) << d.render();
  ASSERT_EQ(m.edits.size(), 2u);
  EXPECT_EQ(m.edits[0].id, "early");  // order 0 before order 5
  const FlattenEdit& f = std::get<FlattenEdit>(m.edits[0].body);
  EXPECT_DOUBLE_EQ(f.height, 30.48);
  EXPECT_DOUBLE_EQ(f.blend, 2.0 * 0.3048);
  EXPECT_EQ(f.mode, FlattenMode::kCut);  // inherited
  const OffsetEdit& o = std::get<OffsetEdit>(m.edits[1].body);
  EXPECT_DOUBLE_EQ(o.dz, 0.3048);
  EXPECT_DOUBLE_EQ(o.blend, 10 * 0.3048);  // inherited, converted
  ASSERT_EQ(o.footprint.polygons.size(), 1u);
  const Polygon& p = o.footprint.polygons[0];
  EXPECT_EQ(p.outer.size(), 4u);       // closing point dropped
  EXPECT_GT(signed_area(p.outer), 0);  // written clockwise, normalised to counter-clockwise
  ASSERT_EQ(p.holes.size(), 1u);
  EXPECT_LT(signed_area(p.holes[0]), 0);  // holes clockwise
}

TEST(Validate, GeoJsonFeatureWithCrs) {
  Diagnostics d;
  Manifest m;
  ASSERT_TRUE(load_manifest((kEdits / "airfield.toml").string(), {}, d, m)) << d.render();
  const Edit* apron = nullptr;
  for (const Edit& e : m.edits)
    if (e.id == "apron") apron = &e;
  ASSERT_NE(apron, nullptr);
  const FlattenEdit& f = std::get<FlattenEdit>(apron->body);
  EXPECT_EQ(f.footprint.crs, "OGC:CRS84");
  ASSERT_EQ(f.footprint.polygons.size(), 1u);
  EXPECT_NEAR(f.footprint.polygons[0].outer[0][0], 15.64, 0.01);  // longitude first
  EXPECT_EQ(f.rule, HeightRule::kMean);
}

}  // namespace
}  // namespace r3dm

namespace r3dm {
namespace {

// Every declared key has its line in the docs: docs/manifest.md or the kind's page.
TEST(Docs, EveryKeyIsDocumented) {
  const fs::path docs = fs::path(R3DM_SOURCE_DIR) / "docs";
  const std::string manifest = slurp(docs / "manifest.md");
  for (const KeyDecl& k : manifest_decl().keys)
    EXPECT_NE(manifest.find("`" + k.name + "`"), std::string::npos) << k.name;
  for (const KeyDecl& k : footprint_decl().keys)
    EXPECT_NE(manifest.find("`" + k.name + "`"), std::string::npos) << k.name;
  for (const EditKind* kind : edit_kinds()) {
    const fs::path page = docs / "edits" / (kind->name + ".md");
    ASSERT_TRUE(fs::exists(page)) << page;
    const std::string text = slurp(page);
    for (const KeyDecl& k : kind->table.keys)
      EXPECT_NE(text.find("`" + k.name + "`"), std::string::npos) << kind->name << "." << k.name;
  }
}

// The ranges in docs/manifest.md are the declared ones (generated by ranges_markdown()).
TEST(Docs, RangesTableMatchesTheDeclarations) {
  const std::string manifest = slurp(fs::path(R3DM_SOURCE_DIR) / "docs/manifest.md");
  EXPECT_NE(manifest.find(ranges_markdown()), std::string::npos)
      << "put this table in docs/manifest.md:\n"
      << ranges_markdown();
}

}  // namespace
}  // namespace r3dm
