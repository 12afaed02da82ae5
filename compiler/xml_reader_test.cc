#include "compiler/xml_reader.h"

#include <gtest/gtest.h>

#include "compiler/edits/offset.h"
#include "compiler/validate.h"

namespace r3dm {
namespace {

// An offset manifest whose <dz> element is `dz` (raw XML), with `prolog` before the root.
std::string manifest(const std::string& dz, const std::string& prolog = "") {
  return "<?xml version=\"1.0\"?>\n" + prolog +
         "<r3dm_edit schema_version=\"1\">\n  <name>x</name>\n  <crs>EPSG:3006+5613</crs>\n"
         "  <edit id=\"e\" kind=\"offset\">\n    " +
         dz +
         "\n    <footprint>\n      <polygon>\n        <point>536956 6475222</point>\n"
         "        <point>537076 6475222</point>\n        <point>537076 6475272</point>\n"
         "      </polygon>\n    </footprint>\n  </edit>\n</r3dm_edit>\n";
}

// The manifest read and validated; diagnostics into `d`.
Manifest read(const std::string& text, Diagnostics& d) {
  auto src = std::make_shared<SourceFile>();
  src->path = "m.xml";
  src->text = text;
  SyntaxTree t;
  if (!read_xml(src, t, d)) return {};
  return validate(t, ValidateOptions{}, d);
}

TEST(XmlReader, TextSplitByACommentOrCdataIsReadWhole) {
  for (const char* dz : {"<dz>1<!-- c -->000</dz>", "<dz>1<![CDATA[000]]></dz>",
                         "<dz><![CDATA[1]]>0<!-- -->00</dz>"}) {
    Diagnostics d;
    const Manifest m = read(manifest(dz), d);
    ASSERT_FALSE(d.has_errors()) << dz << "\n" << d.render();
    ASSERT_EQ(m.edits.size(), 1u);
    EXPECT_EQ(std::get<OffsetEdit>(m.edits[0].body).dz, 1000) << dz;
  }
}

// An editor pointed at the shipped schema (`r3dm-edit schema --xsd`) the standard way: the
// namespace declarations and xsi: attributes are for XML tools, not keys of the manifest.
TEST(XmlReader, SchemaLocationAttributesAreForXmlTools) {
  std::string text = manifest("<dz>2</dz>");
  text.replace(text.find("<r3dm_edit "), 11,
               "<r3dm_edit xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
               "xsi:noNamespaceSchemaLocation=\"manifest.xsd\" ");
  Diagnostics d;
  const Manifest m = read(text, d);
  EXPECT_FALSE(d.has_errors()) << d.render();
  ASSERT_EQ(m.edits.size(), 1u);
}

// A processing instruction inside the document is refused by name, not as a bare
// XML_ERROR_PARSING_DECLARATION.
TEST(XmlReader, AProcessingInstructionIsSaidSo) {
  Diagnostics d;
  read(manifest("<dz>1</dz><?editor keep?>"), d);
  EXPECT_NE(d.render().find("processing instruction"), std::string::npos) << d.render();
}

TEST(XmlReader, AnElementInsideAValueIsAnError) {
  Diagnostics d;
  read(manifest("<dz>1<b>2</b>000</dz>"), d);
  EXPECT_NE(d.render().find("m.xml:6:10: error: <dz> holds a value, not elements"),
            std::string::npos)
      << d.render();
}

TEST(XmlReader, DtdsAndUndefinedEntitiesAreErrorsAtTheirPosition) {
  struct Case {
    std::string text, expect;
  };
  const Case cases[] = {
      {manifest("<dz>1</dz>", "<!DOCTYPE r [ <!ENTITY x SYSTEM \"file:///etc/passwd\"> ]>\n"),
       "m.xml:2:1: error: DOCTYPE and entity declarations are not allowed"},
      {manifest("<dz>1</dz>", "<!DOCTYPE r SYSTEM \"file:///etc/passwd\">\n"),
       "m.xml:2:1: error: DOCTYPE"},
      {manifest("<dz>1&x;</dz>"), "m.xml:6:10: error: undefined entity '&x;'"},
      {manifest("<dz note=\"a &b; c\">1</dz>"), "m.xml:6:17: error: undefined entity '&b;'"},
      {manifest("<dz>1 & 2</dz>"), "m.xml:6:11: error: a bare '&' (write &amp;)"},
  };
  for (const Case& c : cases) {
    Diagnostics d;
    read(c.text, d);
    EXPECT_NE(d.render().find(c.expect), std::string::npos) << d.render();
  }
  // What XML defines is still read, and markup in comments and CDATA is not looked at.
  Diagnostics d;
  const Manifest m = read(
      manifest("<dz>1&#48;&#x30;0</dz><!-- <!DOCTYPE &x; --><note><![CDATA[&y; <!X]]> &lt;&amp;"
               "&gt;&quot;&apos;</note>"),
      d);
  ASSERT_FALSE(d.has_errors()) << d.render();
  EXPECT_EQ(std::get<OffsetEdit>(m.edits[0].body).dz, 1000);
}

// A column counts characters, as a reader does, and the caret stands under the value: "é" is two
// bytes, and a note of them before the error on its line must not push either to the right.
TEST(XmlReader, ColumnsCountCharactersNotBytes) {
  Diagnostics d;
  read(manifest("<note>\u00e9\u00e9\u00e9</note><dz>x</dz>"), d);
  const std::string r = d.render();
  EXPECT_NE(r.find("m.xml:6:25: error: 'dz' must be a number"), std::string::npos) << r;
  const size_t caret = r.find('^'), line = r.rfind('\n', caret);
  EXPECT_EQ(caret - line - 1, 2u + 24u) << r;  // ("  " before the quoted line)
}

// A misspelt element is one error: what it holds is not read, so its 3 <point>s add no
// "duplicate key 'point'" errors.
TEST(XmlReader, AMisspeltElementIsOneError) {
  std::string text = manifest("<dz>1</dz>");
  const size_t at = text.find("<footprint>"), end = text.find("</footprint>");
  text.replace(end, 12, "</footprnt>");
  text.replace(at, 11, "<footprnt>");
  Diagnostics d;
  read(text, d);
  EXPECT_EQ(d.error_count(), 1u) << d.render();
  EXPECT_NE(d.render().find("unknown key 'footprnt'"), std::string::npos) << d.render();
}

// A file saved with lone CRs (classic Mac OS line ends) has its lines as XML defines them, not
// one line: positions name the line of the problem.
TEST(XmlReader, ALoneCarriageReturnEndsALine) {
  std::string text = manifest("<dz>x</dz>");
  for (char& c : text)
    if (c == '\n') c = '\r';
  Diagnostics d;
  read(text, d);
  EXPECT_NE(d.render().find("m.xml:6:9: error: 'dz' must be a number"), std::string::npos)
      << d.render();
}

// Attributes of a value, a point list or a point, and text inside a table or a point list, do
// nothing: each is an error at its place (<dz unit="m">1</dz> under units = ft was 1 ft).
TEST(XmlReader, AttributesAndTextThatWouldDoNothingAreErrors) {
  const std::pair<std::string, std::string> cases[] = {
      {manifest("<dz unit=\"m\">1</dz>"),
       "m.xml:6:9: error: <dz> takes no attributes: unit is not read"},
      {[] {
         std::string t = manifest("<dz>1</dz>");
         t.replace(t.find("<polygon>"), 9, "<polygon crs=\"EPSG:4326\">");
         return t;
       }(),
       "m.xml:8:16: error: <polygon> takes no attributes: crs is not read"},
      {[] {
         std::string t = manifest("<dz>1</dz>");
         t.replace(t.find("<point>"), 7, "<point z=\"99\">");
         return t;
       }(),
       "m.xml:9:16: error: <point> takes no attributes: z is not read"},
      {[] {
         std::string t = manifest("<dz>1</dz>");
         t.replace(t.find("<polygon>"), 9, "<polygon>garbage 1 2");
         return t;
       }(),
       "m.xml:8:16: error: text 'garbage 1 2' inside <polygon> is not read"},
      {manifest("dz = 9 <dz>1</dz>"), "m.xml:6:5: error: text 'dz = 9' inside <edit> is not read"},
  };
  for (const auto& [text, want] : cases) {
    Diagnostics d;
    read(text, d);
    EXPECT_NE(d.render().find(want), std::string::npos) << want << "\n" << d.render();
  }
  Diagnostics ok;
  read(manifest("<dz>1</dz>"), ok);
  EXPECT_EQ(ok.error_count(), 0u) << ok.render();
}

// A feature id is an integer only as an integer is written: "007" is the id as written, as in
// TOML (fmt --to xml writes a TOML string id as its bare text).
TEST(XmlReader, AFeatureIdIsAnIntegerOnlyAsWritten) {
  auto id_of = [](const std::string& v) {
    std::string t = manifest("<dz>1</dz>");
    t.replace(t.find("<polygon>"), t.find("</polygon>") + 10 - t.find("<polygon>"),
              "<geojson>a.geojson</geojson><feature_id>" + v + "</feature_id>");
    auto src = std::make_shared<SourceFile>();
    src->path = "m.xml";
    src->text = t;
    SyntaxTree tree;
    Diagnostics d;
    EXPECT_TRUE(read_xml(src, tree, d)) << d.render();
    const SNode* e = tree.root.get("edit");
    const SNode* f = e && !e->items.empty() ? e->items[0].get("footprint") : nullptr;
    const SNode* id = f ? f->get("feature_id") : nullptr;
    return id ? (id->is_string() ? "s:" + id->str : "i:" + std::to_string(id->integer)) : "?";
  };
  EXPECT_EQ(id_of("7"), "i:7");
  EXPECT_EQ(id_of("-3"), "i:-3");
  EXPECT_EQ(id_of("0"), "i:0");
  EXPECT_EQ(id_of("007"), "s:007");
  EXPECT_EQ(id_of("+5"), "s:+5");
  EXPECT_EQ(id_of("1e3"), "s:1e3");
  EXPECT_EQ(id_of("lot-12"), "s:lot-12");
}

}  // namespace
}  // namespace r3dm
