#include "compiler/schema_gen.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "compiler/edits/edit_kind.h"
#include "compiler/footprint.h"
#include "compiler/manifest_decl.h"
#include "compiler/writer.h"
#include "runtime/json.h"

namespace r3dm {

namespace {

void number_bounds(JsonWriter& j, const KeyDecl& k) {
  if (std::isfinite(k.min)) j.key("minimum").value(k.min, 2);
  if (std::isfinite(k.max)) j.key("maximum").value(k.max, 2);
}

void enum_of(JsonWriter& j, const std::vector<std::string>& c) {
  j.key("enum").begin_array();
  for (const std::string& s : c) j.value(s);
  j.end_array();
}

void point_schema(JsonWriter& j) {
  j.begin_object()
      .key("type")
      .value("array")
      .key("items")
      .begin_object()
      .key("type")
      .value("number")
      .end_object();
  j.key("minItems").value(2).key("maxItems").value(2).end_object();
}
void ring_schema(JsonWriter& j) {
  j.begin_object().key("type").value("array").key("items");
  point_schema(j);
  j.key("minItems").value(3).end_object();
}

void table_schema(JsonWriter& j, const TableDecl& d, const std::string& const_kind = "");

// [x, y, z], z a number or "terrain".
void position_schema(JsonWriter& j, const KeyDecl& k) {
  j.key("type").value("array").key("items").begin_array();
  j.begin_object().key("type").value("number").end_object();
  j.begin_object().key("type").value("number").end_object();
  j.begin_object().key("oneOf").begin_array();
  j.begin_object().key("type").value("number");
  number_bounds(j, k);
  j.end_object();
  j.begin_object().key("const").value("terrain").end_object();
  j.end_array().end_object();
  j.end_array().key("minItems").value(3).key("maxItems").value(3);
}

// A number, or [sx, sy, sz].
void scale_schema(JsonWriter& j, const KeyDecl& k) {
  j.key("oneOf").begin_array();
  j.begin_object().key("type").value("number");
  number_bounds(j, k);
  j.end_object();
  j.begin_object().key("type").value("array").key("items").begin_object().key("type").value(
      "number");
  number_bounds(j, k);
  j.end_object().key("minItems").value(3).key("maxItems").value(3).end_object();
  j.end_array();
}

// The key's default, as a JSON Schema annotation.
void default_of(JsonWriter& j, const KeyDefault& d) {
  switch (d.type) {
    case KeyDefault::Type::kNone:
      break;
    case KeyDefault::Type::kNumber:
      if (d.number == std::floor(d.number) && std::fabs(d.number) < 1e15)
        j.key("default").value(static_cast<long long>(d.number));
      else
        j.key("default").value(d.number, 4);
      break;
    case KeyDefault::Type::kWord:
      j.key("default").value(d.word);
      break;
    case KeyDefault::Type::kBool:
      j.key("default").value(d.boolean);
      break;
  }
}

void key_schema(JsonWriter& j, const KeyDecl& k, const std::string& const_kind) {
  j.begin_object();
  j.key("description").value(k.doc);
  default_of(j, k.def);
  switch (k.type) {
    case KeyType::kString:
    case KeyType::kPath:
      j.key("type").value("string");
      break;
    case KeyType::kChoice:
      if (!const_kind.empty() && k.name == "kind")
        j.key("const").value(const_kind);
      else
        enum_of(j, k.choices);
      break;
    case KeyType::kInteger:
      j.key("type").value("integer");
      number_bounds(j, k);
      break;
    case KeyType::kNumber:
    case KeyType::kLength:
      j.key("type").value("number");
      number_bounds(j, k);
      break;
    case KeyType::kBool:
      j.key("type").value("boolean");
      break;
    case KeyType::kHeight:
      j.key("oneOf").begin_array();
      j.begin_object().key("type").value("number");
      number_bounds(j, k);
      j.end_object();
      j.begin_object();
      enum_of(j, k.choices);
      j.end_object();
      j.end_array();
      break;
    case KeyType::kPosition:
      position_schema(j, k);
      break;
    case KeyType::kScale:
      scale_schema(j, k);
      break;
    case KeyType::kPoints:
      j.key("type").value("array").key("items");
      point_schema(j);
      j.key("minItems").value(3);
      break;
    case KeyType::kRings:
      j.key("type").value("array").key("items");
      ring_schema(j);
      break;
    case KeyType::kTable:
      j.key("allOf").begin_array();
      table_schema(j, *k.table);
      j.end_array();
      break;
    case KeyType::kBoolOrTable:
      j.key("oneOf").begin_array();
      j.begin_object().key("type").value("boolean").end_object();
      table_schema(j, *k.table);
      j.end_array();
      break;
    case KeyType::kId:
      j.key("type").begin_array().value("string").value("integer").end_array();
      break;
    case KeyType::kEdits:
      j.key("type").value("array").key("items").begin_object().key("oneOf").begin_array();
      for (const EditKind* kind : edit_kinds()) table_schema(j, kind->table, kind->name);
      j.end_array().end_object();
      break;
  }
  j.end_object();
}

void table_schema(JsonWriter& j, const TableDecl& d, const std::string& const_kind) {
  j.begin_object();
  j.key("type").value("object");
  j.key("additionalProperties").value(false);
  j.key("properties").begin_object();
  for (const KeyDecl& k : d.keys) {
    j.key(k.name);
    key_schema(j, k, const_kind);
  }
  j.end_object();
  j.key("required").begin_array();
  for (const KeyDecl& k : d.keys)
    if (k.required) j.value(k.name);
  j.end_array();
  j.end_object();
}

}  // namespace

std::string manifest_json_schema() {
  JsonWriter j;
  j.begin_object();
  j.key("$schema").value("http://json-schema.org/draft-07/schema#");
  j.key("$id").value("https://r3dm-edit.invalid/schemas/manifest.schema.json");
  j.key("title").value(
      "r3dm-edit manifest (TOML form) - generated by 'r3dm-edit schema --json'; do not edit");
  j.key("allOf").begin_array();
  table_schema(j, manifest_decl());
  j.end_array();
  j.end_object();
  return j.str();
}

namespace {

std::string xml_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<')
      o += "&lt;";
    else if (c == '>')
      o += "&gt;";
    else if (c == '&')
      o += "&amp;";
    else if (c == '"')
      o += "&quot;";
    else
      o += c;
  }
  return o;
}

struct Xsd {
  std::string out;
  std::set<std::string> types_done;
  std::string types;  // named simple/complex types, appended at the end

  std::string enum_type(const KeyDecl& k) {
    std::string name = "choice_" + k.name;
    if (types_done.insert(name).second) {
      types += "  <xs:simpleType name=\"" + name + "\">\n    <xs:restriction base=\"xs:token\">\n";
      for (const std::string& c : k.choices)
        types += "      <xs:enumeration value=\"" + c + "\"/>\n";
      types += "    </xs:restriction>\n  </xs:simpleType>\n";
    }
    return name;
  }

  // xs:double, or a named restriction of it when the key declares a range.
  std::string double_type(const KeyDecl& k) {
    if (!std::isfinite(k.min) && !std::isfinite(k.max)) return "xs:double";
    auto num = [](double v) {
      char b[32];
      std::snprintf(b, sizeof b, "%g", v);
      return std::string(b);
    };
    std::string name = "double";
    for (double v : {k.min, k.max}) {
      std::string t = std::isfinite(v) ? num(v) : "any";
      for (char& c : t)
        if (c == '-')
          c = 'm';
        else if (c == '+' || c == '.')
          c = '_';
      name += "_" + t;
    }
    if (types_done.insert(name).second) {
      types += "  <xs:simpleType name=\"" + name + "\">\n    <xs:restriction base=\"xs:double\">\n";
      if (std::isfinite(k.min)) types += "      <xs:minInclusive value=\"" + num(k.min) + "\"/>\n";
      if (std::isfinite(k.max)) types += "      <xs:maxInclusive value=\"" + num(k.max) + "\"/>\n";
      types += "    </xs:restriction>\n  </xs:simpleType>\n";
    }
    return name;
  }

  std::string type_of(const KeyDecl& k) {
    switch (k.type) {
      case KeyType::kString:
      case KeyType::kPath:
      case KeyType::kId:
        return "xs:string";
      case KeyType::kChoice:
        return enum_type(k);
      case KeyType::kInteger:
        return "xs:integer";
      case KeyType::kNumber:
      case KeyType::kLength:
        return double_type(k);
      case KeyType::kBool:
        return "xs:boolean";
      case KeyType::kHeight: {
        const std::string e = enum_type(k), d = double_type(k), name = "height_" + k.name;
        if (types_done.insert(name).second)
          types += "  <xs:simpleType name=\"" + name + "\">\n    <xs:union memberTypes=\"" + d +
                   " " + e + "\"/>\n  </xs:simpleType>\n";
        return name;
      }
      case KeyType::kPosition:
        return "position";
      case KeyType::kScale: {
        const std::string d = double_type(k);
        if (types_done.insert("scale").second)
          types += "  <xs:simpleType name=\"scale_factors\"><xs:list itemType=\"" + d +
                   "\"/></xs:simpleType>\n"
                   "  <xs:simpleType name=\"scale\"><xs:restriction "
                   "base=\"scale_factors\"><xs:minLength value=\"1\"/>"
                   "<xs:maxLength value=\"3\"/></xs:restriction></xs:simpleType>\n";
        return "scale";
      }
      case KeyType::kPoints:
      case KeyType::kRings:
        return "ring";
      default:
        return "";
    }
  }

  // An element for each key (attributes handled by the caller).
  void element(const KeyDecl& k, const std::string& ind) {
    const std::string doc = ind + "  <xs:annotation><xs:documentation>" + xml_escape(k.doc) +
                            "</xs:documentation></xs:annotation>\n";
    const std::string name = k.type == KeyType::kRings ? "hole" : k.name;
    if (k.type == KeyType::kTable || k.type == KeyType::kBoolOrTable) {
      out += ind + "<xs:element name=\"" + name + "\">\n" + doc;
      complex(*k.table, ind + "  ", k.type == KeyType::kBoolOrTable, {});
      out += ind + "</xs:element>\n";
    } else {
      out += ind + "<xs:element name=\"" + name + "\" type=\"" + type_of(k) + "\">\n" + doc + ind +
             "</xs:element>\n";
    }
  }

  void complex(const TableDecl& d, const std::string& ind, bool mixed,
               const std::vector<std::string>& attributes) {
    out += ind + "<xs:complexType" + (mixed ? " mixed=\"true\"" : "") + ">\n";
    out += ind + "  <xs:choice minOccurs=\"0\" maxOccurs=\"unbounded\">\n";
    for (const KeyDecl& k : d.keys) {
      if (std::find(attributes.begin(), attributes.end(), k.name) != attributes.end()) continue;
      if (k.type == KeyType::kEdits) {
        edit_element(ind + "    ");
        continue;
      }
      element(k, ind + "    ");
    }
    out += ind + "  </xs:choice>\n";
    for (const std::string& a : attributes) {
      const KeyDecl* k = d.find(a);
      out += ind + "  <xs:attribute name=\"" + a + "\" type=\"" + type_of(*k) + "\"" +
             (k->required ? " use=\"required\"" : "") + "/>\n";
    }
    out += ind + "</xs:complexType>\n";
  }

  // XSD 1.0 cannot switch on the kind attribute: an edit may hold the keys of every kind;
  // r3dm-edit validate reports keys that do not belong to the edit's kind.
  void edit_element(const std::string& ind) {
    TableDecl all{"edit", {}};
    for (const EditKind* kind : edit_kinds())
      for (const KeyDecl& k : kind->table.keys)
        if (!all.find(k.name)) all.keys.push_back(k);
    out += ind + "<xs:element name=\"edit\">\n";
    complex(all, ind + "  ", false, {"id", "kind"});
    out += ind + "</xs:element>\n";
  }
};

}  // namespace

std::string manifest_xsd() {
  Xsd x;
  x.out =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<!-- r3dm-edit manifest (XML form) - generated by r3dm-edit schema (xsd option); do not "
      "edit -->\n"
      "<xs:schema xmlns:xs=\"http://www.w3.org/2001/XMLSchema\" elementFormDefault=\"qualified\">\n"
      "  <xs:element name=\"r3dm_edit\">\n";
  x.complex(manifest_decl(), "    ", false, {"schema_version"});
  x.out += "  </xs:element>\n";
  x.out +=
      "  <xs:simpleType name=\"numbers\"><xs:list itemType=\"xs:double\"/></xs:simpleType>\n"
      "  <xs:simpleType name=\"pair\"><xs:restriction base=\"numbers\"><xs:length "
      "value=\"2\"/></xs:restriction></xs:simpleType>\n"
      "  <xs:simpleType name=\"position\">\n"
      "    <xs:restriction base=\"xs:token\"><xs:pattern "
      "value=\"\\S+\\s+\\S+\\s+\\S+\"/></xs:restriction>\n"
      "  </xs:simpleType>\n"
      "  <xs:complexType name=\"ring\">\n"
      "    <xs:sequence><xs:element name=\"point\" type=\"pair\" minOccurs=\"3\" "
      "maxOccurs=\"unbounded\"/></xs:sequence>\n"
      "  </xs:complexType>\n";
  x.out += x.types + "</xs:schema>\n";
  return x.out;
}

namespace {

void ranges_rows(const TableDecl& d, const std::string& where, std::set<std::string>& seen,
                 std::string& out) {
  auto num = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", v);
    return std::string(b);
  };
  for (const KeyDecl& k : d.keys) {
    if (k.table) ranges_rows(*k.table, where + (where.empty() ? "" : ".") + k.name, seen, out);
    if (!std::isfinite(k.min) && !std::isfinite(k.max)) continue;
    const std::string what = k.type == KeyType::kPosition ? "z of `" + k.name + "`"
                             : k.type == KeyType::kScale  ? "`" + k.name + "` (each factor)"
                                                          : "`" + k.name + "`";
    const std::string range = !std::isfinite(k.max)   ? ">= " + num(k.min)
                              : !std::isfinite(k.min) ? "<= " + num(k.max)
                                                      : num(k.min) + " .. " + num(k.max);
    const std::string row =
        "| " + what + " | " + (where.empty() ? "top level" : where) + " | " + range + " |\n";
    if (seen.insert(row).second) out += row;
  }
}

}  // namespace

std::string ranges_markdown() {
  std::string out = "| key | in | valid range |\n|---|---|---|\n";
  std::set<std::string> seen;
  ranges_rows(manifest_decl(), "", seen, out);
  for (const EditKind* kind : edit_kinds()) ranges_rows(kind->table, kind->name, seen, out);
  return out;
}

}  // namespace r3dm
