#include "compiler/writer.h"

#include <tinyxml2.h>

#include <charconv>
#include <cmath>
#include <functional>

#include "compiler/edits/edit_kind.h"
#include "compiler/manifest_decl.h"
#include "runtime/json.h"

namespace r3dm {

std::string format_float(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (v == 0) v = 0;  // no "-0.0"
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, r.ptr);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

namespace {

// The declaration of a table member, following edits to their kind.
const TableDecl* edit_decl(const SNode& edit) {
  const SNode* k = edit.get("kind");
  const EditKind* kind = k && k->is_string() ? find_edit_kind(k->str) : nullptr;
  return kind ? &kind->table : nullptr;
}

bool is_float_key(const KeyDecl& k) {
  return k.type == KeyType::kNumber || k.type == KeyType::kLength || k.type == KeyType::kHeight ||
         k.type == KeyType::kPosition || k.type == KeyType::kScale || k.type == KeyType::kPoints ||
         k.type == KeyType::kRings;
}

std::string number_text(const SNode& v, bool as_float) {
  if (v.type == SNode::Type::kInteger && !as_float) return std::to_string(v.integer);
  return format_float(v.number);
}

// TOML basic strings take JSON's escapes, plus DEL.
std::string toml_string(const std::string& s) { return JsonWriter::quote(s, true); }

std::string toml_scalar(const SNode& v, bool as_float) {
  switch (v.type) {
    case SNode::Type::kString:
      return toml_string(v.str);
    case SNode::Type::kBool:
      return v.boolean ? "true" : "false";
    case SNode::Type::kInteger:
    case SNode::Type::kFloat:
      return number_text(v, as_float);
    case SNode::Type::kArray: {
      std::string s = "[";
      for (size_t i = 0; i < v.items.size(); ++i)
        s += (i ? ", " : "") + toml_scalar(v.items[i], as_float);
      return s + "]";
    }
    case SNode::Type::kTable:
      return "{}";
    case SNode::Type::kDateTime:
      return v.str;
  }
  return "";
}

std::string toml_ring(const SNode& ring, const std::string& indent) {
  std::string s = "[\n";
  for (const SNode& p : ring.items) s += indent + "  " + toml_scalar(p, true) + ",\n";
  return s + indent + "]";
}

// Members of `t` in declared order: scalars first (TOML needs them before sub-tables).
void toml_table(std::string& out, const SNode& t, const TableDecl& decl, const std::string& path) {
  std::vector<std::pair<const KeyDecl*, const SNode*>> tables;
  for (const KeyDecl& k : decl.keys) {
    const SNode* v = t.get(k.name);
    if (!v || k.type == KeyType::kEdits) continue;
    if (v->is_table()) {
      tables.push_back({&k, v});
      continue;
    }
    out += k.name + " = ";
    if (k.type == KeyType::kPoints)
      out += toml_ring(*v, "");
    else if (k.type == KeyType::kRings) {
      out += "[\n";
      for (const SNode& r : v->items) out += "  " + toml_ring(r, "  ") + ",\n";
      out += "]";
    } else {
      out += toml_scalar(*v, is_float_key(k));
    }
    out += "\n";
  }
  for (auto [k, v] : tables) {
    const std::string sub = path.empty() ? k->name : path + "." + k->name;
    out += "\n[" + sub + "]\n";
    toml_table(out, *v, *k->table, sub);
  }
}

}  // namespace

std::string write_toml(const SyntaxTree& tree) {
  std::string out;
  toml_table(out, tree.root, manifest_decl(), "");
  if (const SNode* edits = tree.root.get("edit"))
    for (const SNode& e : edits->items) {
      out += "\n[[edit]]\n";
      if (const TableDecl* d = edit_decl(e)) toml_table(out, e, *d, "edit");
    }
  return out;
}

namespace {

using tinyxml2::XMLDocument;
using tinyxml2::XMLElement;

std::string xml_scalar(const SNode& v, bool as_float) {
  switch (v.type) {
    case SNode::Type::kString:
    case SNode::Type::kDateTime:
      return v.str;
    case SNode::Type::kBool:
      return v.boolean ? "true" : "false";
    case SNode::Type::kArray: {
      std::string s;
      for (size_t i = 0; i < v.items.size(); ++i)
        s += (i ? " " : "") + xml_scalar(v.items[i], as_float);
      return s;
    }
    default:
      return number_text(v, as_float);
  }
}

void xml_points(XMLElement* parent, const char* name, const SNode& ring) {
  XMLElement* e = parent->InsertNewChildElement(name);
  for (const SNode& p : ring.items)
    e->InsertNewChildElement("point")->SetText(xml_scalar(p, true).c_str());
}

// Keys written as attributes rather than elements.
bool is_attribute(const TableDecl& decl, const std::string& key) {
  return (&decl == &manifest_decl() && key == "schema_version") ||
         (decl.name.rfind("edit", 0) == 0 && (key == "id" || key == "kind"));
}

void xml_table(XMLElement* e, const SNode& t, const TableDecl& decl) {
  for (const KeyDecl& k : decl.keys) {
    const SNode* v = t.get(k.name);
    if (!v) continue;
    if (k.type == KeyType::kEdits) {
      for (const SNode& edit : v->items) {
        XMLElement* x = e->InsertNewChildElement("edit");
        if (const TableDecl* d = edit_decl(edit)) xml_table(x, edit, *d);
      }
    } else if (is_attribute(decl, k.name)) {
      e->SetAttribute(k.name.c_str(), xml_scalar(*v, false).c_str());
    } else if (k.type == KeyType::kPoints) {
      xml_points(e, k.name.c_str(), *v);
    } else if (k.type == KeyType::kRings) {
      for (const SNode& r : v->items) xml_points(e, "hole", r);
    } else if (v->is_table()) {
      xml_table(e->InsertNewChildElement(k.name.c_str()), *v, *k.table);
    } else {
      e->InsertNewChildElement(k.name.c_str())->SetText(xml_scalar(*v, is_float_key(k)).c_str());
    }
  }
}

}  // namespace

std::string write_xml(const SyntaxTree& tree) {
  XMLDocument doc;
  doc.InsertEndChild(doc.NewDeclaration());
  XMLElement* root = doc.NewElement("r3dm_edit");
  doc.InsertEndChild(root);
  xml_table(root, tree.root, manifest_decl());
  tinyxml2::XMLPrinter printer;
  doc.Print(&printer);
  return std::string(printer.CStr());
}

}  // namespace r3dm
