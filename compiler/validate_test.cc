#include "compiler/validate.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>

#include "compiler/edits/edit_kind.h"
#include "compiler/footprint.h"
#include "compiler/suggest.h"
#include "compiler/toml_reader.h"

namespace r3dm {
namespace {

Manifest validate_text(const std::string& toml, Diagnostics& d) {
  auto src = std::make_shared<SourceFile>();
  src->path = "m.toml";
  src->text = toml;
  SyntaxTree t;
  EXPECT_TRUE(read_toml(src, t, d)) << d.render();
  return validate(t, {}, d);
}

constexpr const char* kHead = "schema_version = 1\ncrs = \"EPSG:3006\"\n";
constexpr const char* kSquare =
    "footprint = { polygon = [[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]] }\n";

// Every declaration's default is a value the declaration itself accepts: one place for defaults
// cannot hold one that validation would refuse.
void check_defaults(const TableDecl& t, const std::string& where) {
  for (const KeyDecl& k : t.keys) {
    const std::string name = where + "." + k.name;
    if (k.required) {
      EXPECT_FALSE(k.def.given()) << name << ": a required key has no default";
    }
    if (k.def.type == KeyDefault::Type::kWord && !k.choices.empty()) {
      EXPECT_NE(std::find(k.choices.begin(), k.choices.end(), k.def.word), k.choices.end()) << name;
    }
    if (k.def.type == KeyDefault::Type::kNumber) {
      EXPECT_GE(k.def.number, k.min) << name;
      EXPECT_LE(k.def.number, k.max) << name;
      if (k.type == KeyType::kLength) {
        EXPECT_EQ(k.def.number, 0.0) << name << ": lowering does not scale defaults by 'units'";
      }
    }
    if (k.table) check_defaults(*k.table, name);
  }
}

TEST(Validate, EveryDefaultIsValidForItsKey) {
  check_defaults(manifest_decl(), "manifest");
  for (const EditKind* kind : edit_kinds()) check_defaults(kind->table, kind->name);
}

template <class... Kind>
std::vector<std::string> body_kinds(const std::variant<Kind...>*) {
  return {Kind::kKind...};
}

TEST(Validate, KindsComeFromTheEditBodyTypes) {
  std::vector<std::string> names;
  for (const EditKind* k : edit_kinds()) names.push_back(k->name);
  EXPECT_EQ(names, body_kinds(static_cast<const EditBody*>(nullptr)));
  EXPECT_GE(names.size(), 4u);
  EXPECT_EQ(common_edit_keys()[1].choices, names) << "the 'kind' key's choices";
  for (const EditKind* k : edit_kinds()) EXPECT_EQ(find_edit_kind(k->name), k);
  EXPECT_EQ(find_edit_kind("no-such-kind"), nullptr);
}

TEST(Validate, AbsentKeysTakeTheirDeclaredDefaults) {
  Diagnostics d;
  const Manifest m =
      validate_text(std::string(kHead) + "[[edit]]\nid = \"a\"\nkind = \"flatten\"\n" +
                        "height = 3.0\n" + kSquare,
                    d);
  ASSERT_FALSE(d.has_errors()) << d.render();
  const FlattenEdit& f = std::get<FlattenEdit>(m.edits.at(0).body);
  const TableDecl& decl = FlattenEdit::decl().table;
  EXPECT_EQ(word(f.mode), decl.key("mode").def.word);
  EXPECT_EQ(word(f.propagate), decl.key("propagate").def.word);
  EXPECT_EQ(f.blend, decl.key("blend").def.number);
  EXPECT_TRUE(m.edits[0].enabled);
}

TEST(Validate, DefaultsTableIsInheritedAndAnEditsOwnKeyWins) {
  Diagnostics d;
  const Manifest m = validate_text(std::string(kHead) +
                                       "[defaults]\npropagate = \"nearest\"\nmode = \"fill\"\n\n"
                                       "[[edit]]\nid = \"a\"\nkind = \"flatten\"\nheight = 3.0\n" +
                                       kSquare +
                                       "\n[[edit]]\nid = \"b\"\nkind = \"flatten\"\nheight = 3.0\n"
                                       "propagate = \"linear\"\n" +
                                       kSquare,
                                   d);
  ASSERT_FALSE(d.has_errors()) << d.render();
  EXPECT_EQ(std::get<FlattenEdit>(m.edits[0].body).propagate, Propagation::kNearest);
  EXPECT_EQ(std::get<FlattenEdit>(m.edits[0].body).mode, FlattenMode::kFill);
  EXPECT_EQ(std::get<FlattenEdit>(m.edits[1].body).propagate, Propagation::kLinear);
}

TEST(Validate, AnUnknownKindIsAnErrorNamingTheKinds) {
  Diagnostics d;
  validate_text(std::string(kHead) + "[[edit]]\nid = \"a\"\nkind = \"no-such-kind\"\n", d);
  EXPECT_TRUE(d.has_errors());
  EXPECT_NE(d.render().find("no-such-kind"), std::string::npos) << d.render();
  Diagnostics d2;
  validate_text(std::string(kHead) + "[[edit]]\nid = \"a\"\n", d2);
  std::string names;
  for (const EditKind* k : edit_kinds()) names += (names.empty() ? "" : ", ") + k->name;
  EXPECT_NE(d2.render().find("(one of " + names + ")"), std::string::npos) << d2.render();
}

TEST(Validate, ChoicesBecomeEnumsOnce) {
  Diagnostics d;
  const Manifest m = validate_text(std::string(kHead) +
                                       "[[edit]]\nid = \"o\"\nkind = \"offset\"\ndz = -1.0\n"
                                       "propagate = \"raycast\"\n" +
                                       kSquare,
                                   d);
  ASSERT_FALSE(d.has_errors()) << d.render();
  const OffsetEdit* o = m.edits.at(0).as<OffsetEdit>();
  ASSERT_NE(o, nullptr);
  EXPECT_STREQ(m.edits[0].kind(), "offset");
  EXPECT_EQ(o->propagate, Propagation::kRaycast);
  EXPECT_EQ(o->dz, -1.0);
}

// A manifest saved as UTF-16 (with or without a byte-order mark) is said to be one, with no
// line of garbage bytes under the message.
TEST(ParseManifestFile, Utf16IsSaidSo) {
  const std::filesystem::path f = std::filesystem::temp_directory_path() / "r3dm-utf16.toml";
  for (const std::string& text : {std::string("\xFF\xFEs\0c\0", 6), std::string("s\0c\0h\0", 6)}) {
    { std::ofstream(f, std::ios::binary) << text; }
    SyntaxTree t;
    Diagnostics d;
    EXPECT_FALSE(parse_manifest_file(f.string(), t, d));
    EXPECT_NE(d.render().find("is not UTF-8 (UTF-16"), std::string::npos) << d.render();
    EXPECT_EQ(d.render().find('\0'), std::string::npos);
  }
  std::filesystem::remove(f);
}

// Did you mean: two letters swapped are one typo ("blned" had no suggestion, "hieght" had one).
TEST(Suggest, ASwapOfNeighboursIsOneEdit) {
  EXPECT_EQ(edit_distance("blned", "blend"), 1u);
  EXPECT_EQ(edit_distance("ab", "ba"), 1u);
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(suggest("blned", {"mode", "blend", "height"}), "blend");
  EXPECT_EQ(suggest("zzzzz", {"blend"}), "");
}

// One mistake is one error: a ring of x, y, z points pasted from a 3-D export, holes written
// as one ring, a GeoJSON's projected coordinates read as longitude, latitude. And a mistake
// repeated in thousands of edits shows its first 50, then how many more there are.
TEST(Validate, OneMistakeIsOneError) {
  std::string ring = "polygon = [";
  for (int i = 0; i < 300; ++i)
    ring += "[" + std::to_string(std::cos(i * 0.02) * 10) + ", " +
            std::to_string(std::sin(i * 0.02) * 10) + ", 60.0], ";
  ring += "]";
  Diagnostics d;
  validate_text(std::string(kHead) +
                    "[[edit]]\nid = \"e\"\nkind = \"offset\"\ndz = 1.0\nfootprint = { " + ring +
                    " }\n",
                d);
  EXPECT_EQ(d.error_count(), 1u) << d.render();
  EXPECT_NE(d.render().find("so are 299 more of its 300 points (x, y, z from a 3-D export?"),
            std::string::npos)
      << d.render();
  Diagnostics h;
  validate_text(std::string(kHead) +
                    "[[edit]]\nid = \"e\"\nkind = \"offset\"\ndz = 1.0\nfootprint = { polygon = "
                    "[[0.0, 0.0], [10.0, 0.0], [10.0, 10.0]], holes = [[1.0, 1.0], [2.0, 1.0], "
                    "[2.0, 2.0]] }\n",
                h);
  EXPECT_EQ(h.error_count(), 1u) << h.render();
  EXPECT_NE(h.render().find("'holes' is a list of rings"), std::string::npos) << h.render();
  std::string many = kHead;
  for (int i = 0; i < 200; ++i)
    many += "[[edit]]\nid = \"e" + std::to_string(i) +
            "\"\nkind = \"offset\"\ndz = 1.0\nbelnd = 2.0\n" + kSquare;
  Diagnostics m;
  validate_text(many, m);
  EXPECT_EQ(m.error_count(), 200u);
  const std::string r = m.render();
  EXPECT_NE(r.find("note: 150 more error(s) and 0 more warning(s) not shown"), std::string::npos)
      << r.substr(r.size() - 300);
  EXPECT_EQ(r.find("'e50'"), std::string::npos);
}

}  // namespace
}  // namespace r3dm
