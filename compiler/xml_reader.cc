#include "compiler/xml_reader.h"

#include <tinyxml2.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include "compiler/edits/edit_kind.h"
#include "compiler/footprint.h"
#include "compiler/manifest_decl.h"

namespace r3dm {

namespace {

using tinyxml2::XMLAttribute;
using tinyxml2::XMLElement;
using tinyxml2::XMLNode;

struct Reader {
  std::shared_ptr<const SourceFile> src;
  Diagnostics& diags;
  std::vector<Loc>* comments;

  // Column of `needle` on a line (1-based), or 1.
  int column(int line, const std::string& needle, int from = 0) const {
    const std::string t = src->line_text(line);
    const size_t p = t.find(needle, size_t(from));
    return p == std::string::npos ? 1 : int(p) + 1;
  }
  Loc element_loc(const XMLElement* e) const {
    return Loc{src, e->GetLineNum(), column(e->GetLineNum(), std::string("<") + e->Name())};
  }
  // Where an element's text starts (same line as the tag in the canonical form).
  Loc text_loc(const XMLElement* e) const {
    Loc l = element_loc(e);
    const std::string t = src->line_text(l.line);
    const size_t gt = t.find('>', size_t(l.col - 1));
    if (gt != std::string::npos && gt + 1 < t.size()) {
      size_t p = gt + 1;
      while (p < t.size() && (t[p] == ' ' || t[p] == '\t')) ++p;
      l.col = int(p) + 1;
    }
    return l;
  }

  // All character data of `e`'s own children, in order. XML splits it at comments and CDATA
  // sections ("1<!-- c -->000" and "1<![CDATA[000]]>" are both "1000"); GetText() would give
  // the first piece only.
  static std::string text_of(const XMLElement* e) {
    std::string s;
    for (const XMLNode* n = e->FirstChild(); n; n = n->NextSibling())
      if (const tinyxml2::XMLText* t = n->ToText()) s += t->Value();
    return s;
  }

  static SNode scalar_number(const std::string& word, const Loc& at, bool integer_only) {
    SNode s;
    s.loc = s.key_loc = at;
    const char* b = word.c_str();
    char* end = nullptr;
    // Decimal only: strtod would also read hexadecimal ("0x10") and hex floats.
    if (!word.empty() && word.find_first_of("xX") == std::string::npos) {
      errno = 0;
      const long long i = std::strtoll(b, &end, 10);
      if (end == b + word.size() && errno == 0) {
        s.type = SNode::Type::kInteger;
        s.integer = i;
        s.number = double(i);
        return s;
      }
      const double d = std::strtod(b, &end);
      if (end == b + word.size() && !integer_only) {
        s.type = SNode::Type::kFloat;
        s.number = d;
        return s;
      }
      if (end == b + word.size()) {
        s.type = SNode::Type::kFloat;  // "1.5" where an integer is expected: validation says so
        s.number = d;
        return s;
      }
    }
    s.type = SNode::Type::kString;
    s.str = word;
    return s;
  }

  static std::vector<std::string> words(const std::string& text) {
    std::string t = text;
    for (char& c : t)
      if (c == ',') c = ' ';
    std::istringstream in(t);
    std::vector<std::string> w;
    for (std::string x; in >> x;) w.push_back(x);
    return w;
  }

  // A value from text, typed by its declaration (nullptr: infer).
  SNode typed(const std::string& raw, const KeyDecl* k, const Loc& at) {
    const std::string text = trim(raw);
    SNode s;
    s.loc = s.key_loc = at;
    const KeyType t = k ? k->type : KeyType::kString;
    switch (t) {
      case KeyType::kInteger:
        return scalar_number(text, at, true);
      case KeyType::kNumber:
      case KeyType::kLength:
      case KeyType::kHeight:
        return scalar_number(text, at, false);
      case KeyType::kId: {
        // An integer only as an integer is written (7, -3): "007", "+5" or "1e3" are ids as
        // written, as a TOML string keeps them (fmt --to xml writes either as its text).
        const bool integer =
            !text.empty() && text.size() < 19 &&
            text.find_first_not_of("0123456789", text[0] == '-') == std::string::npos &&
            text.size() > size_t(text[0] == '-') && (text[text[0] == '-'] != '0' || text == "0");
        if (integer) return scalar_number(text, at, true);
        s.type = SNode::Type::kString;
        s.str = text;
        return s;
      }
      case KeyType::kBool:
      case KeyType::kBoolOrTable:
        if (text == "true" || text == "false") {
          s.type = SNode::Type::kBool;
          s.boolean = text == "true";
          return s;
        }
        s.type = SNode::Type::kString;
        s.str = text;
        return s;
      case KeyType::kPosition:
      case KeyType::kScale: {
        const auto w = words(text);
        if (t == KeyType::kScale && w.size() == 1) return scalar_number(w[0], at, false);
        s.type = SNode::Type::kArray;
        for (const std::string& x : w) s.items.push_back(scalar_number(x, at, false));
        return s;
      }
      default:
        if (!k) {
          // Undeclared key: keep numbers and booleans as such so fmt round-trips them.
          if (text == "true" || text == "false") {
            s.type = SNode::Type::kBool;
            s.boolean = text == "true";
            return s;
          }
          SNode n = scalar_number(text, at, false);
          if (n.is_number()) return n;
        }
        s.type = SNode::Type::kString;
        s.str = k && (k->type == KeyType::kString) ? raw_text(raw) : text;
        return s;
    }
  }
  static std::string trim(const std::string& s) {
    const size_t b = s.find_first_not_of(" \t\r\n"), e = s.find_last_not_of(" \t\r\n");
    return b == std::string::npos ? "" : s.substr(b, e - b + 1);
  }
  // Free text keeps inner line breaks but not the indentation around it.
  static std::string raw_text(const std::string& s) { return trim(s); }

  // Namespace declarations and XML Schema instance attributes are for XML tools, such as
  // xsi:noNamespaceSchemaLocation pointing an editor at `r3dm-edit schema --xsd`: never keys.
  static bool for_xml_tools(const std::string& name) {
    return name == "xmlns" || name.rfind("xmlns:", 0) == 0 || name.rfind("xsi:", 0) == 0;
  }
  // An element that holds a value or points takes no attributes, and a table or a point list no
  // text of its own: either would silently do nothing (<height unit="m">, <polygon crs=...>).
  void no_attributes(const XMLElement* e, const char* why) {
    for (const XMLAttribute* a = e->FirstAttribute(); a; a = a->Next()) {
      const std::string name = a->Name();
      if (for_xml_tools(name)) continue;
      diags.error(Loc{src, e->GetLineNum(), column(e->GetLineNum(), name + "=")},
                  "<" + std::string(e->Name()) + "> takes no attributes: " + name +
                      " is not read (" + why + ")");
    }
  }
  void no_text(const XMLElement* e) {
    for (const XMLNode* n = e->FirstChild(); n; n = n->NextSibling())
      if (const tinyxml2::XMLText* t = n->ToText(); t && !trim(t->Value()).empty()) {
        std::string shown = trim(t->Value());
        if (shown.size() > 40) shown = shown.substr(0, 37) + "...";
        // (tinyxml2 numbers a text node by the line of its first character that is not space.)
        const int line = n->GetLineNum();
        diags.error(
            Loc{src, line, column(line, shown.substr(0, 8))},
            "text '" + shown + "' inside <" + e->Name() + "> is not read: it holds elements only");
        return;
      }
  }

  SNode points(const XMLElement* e) {
    no_attributes(e, "a footprint's keys are elements of <footprint>");
    no_text(e);
    SNode arr;
    arr.type = SNode::Type::kArray;
    arr.loc = arr.key_loc = element_loc(e);
    for (const XMLElement* p = e->FirstChildElement(); p; p = p->NextSiblingElement()) {
      if (std::string(p->Name()) != "point") {
        diags.error(element_loc(p), "<" + std::string(e->Name()) +
                                        "> holds <point> elements, not <" + p->Name() + ">");
        continue;
      }
      no_attributes(p, "a point is its x y values, as text");
      SNode pt;
      pt.type = SNode::Type::kArray;
      pt.loc = pt.key_loc = element_loc(p);
      for (const std::string& w : words(text_of(p)))
        pt.items.push_back(scalar_number(w, text_loc(p), false));
      arr.items.push_back(std::move(pt));
    }
    return arr;
  }

  // A key twice is an error in a declared table; an undeclared one (a misspelt <footprnt>, an
  // edit of an unknown kind) is an error of its own, and what it holds is never read: its
  // repeated <point>s must not add one "duplicate key" error each.
  void add_member(SNode& table, const std::string& key, SNode v, bool declared = true) {
    for (const SNode& existing : table.members)
      if (declared && existing.key == key) {
        diags.error(v.key_loc, "duplicate key '" + key + "'");
        diags.note(existing.key_loc, "first set here");
        return;
      }
    v.key = key;
    table.members.push_back(std::move(v));
  }

  void collect_comments(const XMLElement* e) {
    for (const XMLNode* n = e->FirstChild(); n; n = n->NextSibling())
      if (n->ToComment())
        comments->push_back(Loc{src, n->GetLineNum(), column(n->GetLineNum(), "<!--")});
  }

  // Attributes and child elements of `e` as a table declared by `decl` (nullptr: undeclared).
  SNode table(const XMLElement* e, const TableDecl* decl) {
    SNode t;
    t.type = SNode::Type::kTable;
    t.loc = t.key_loc = element_loc(e);
    collect_comments(e);
    no_text(e);
    for (const XMLAttribute* a = e->FirstAttribute(); a; a = a->Next()) {
      if (for_xml_tools(a->Name())) continue;
      const KeyDecl* k = decl ? decl->find(a->Name()) : nullptr;
      Loc at{src, e->GetLineNum(), column(e->GetLineNum(), std::string(a->Name()) + "=")};
      SNode v = typed(a->Value(), k, at);
      Loc vat = at;
      vat.col += int(std::string(a->Name()).size()) + 2;
      v.loc = vat;
      v.key_loc = at;
      add_member(t, a->Name(), std::move(v), decl != nullptr);
    }
    SNode holes, edits;
    holes.type = edits.type = SNode::Type::kArray;
    for (const XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
      const std::string name = c->Name();
      const Loc at = element_loc(c);
      if (decl == &footprint_decl() && name == "hole") {
        if (holes.items.empty()) holes.loc = holes.key_loc = at;
        holes.items.push_back(points(c));
        continue;
      }
      if (decl == &manifest_decl() && name == "edit") {
        if (edits.items.empty()) edits.loc = edits.key_loc = at;
        const char* kind = c->Attribute("kind");
        const EditKind* k = kind ? find_edit_kind(kind) : nullptr;
        edits.items.push_back(table(c, k ? &k->table : nullptr));
        continue;
      }
      const KeyDecl* k = decl ? decl->find(name) : nullptr;
      SNode v;
      if (k && k->type == KeyType::kPoints) {
        v = points(c);
      } else if ((k && (k->type == KeyType::kTable ||
                        (k->type == KeyType::kBoolOrTable && c->FirstChildElement()))) ||
                 (!k && c->FirstChildElement())) {
        v = table(c, k ? k->table : nullptr);
      } else {
        // A value is text only: an element inside it would silently drop what it holds.
        if (const XMLElement* inner = c->FirstChildElement())
          diags.error(element_loc(inner), "<" + name + "> holds a value, not elements: <" +
                                              inner->Name() + "> is not read");
        no_attributes(c, "a value is the element's text; lengths are in the manifest's units");
        v = typed(text_of(c), k, text_loc(c));
      }
      v.key_loc = at;
      add_member(t, name, std::move(v), decl != nullptr);
    }
    if (!holes.items.empty()) add_member(t, "holes", std::move(holes));
    if (!edits.items.empty()) add_member(t, "edit", std::move(edits));
    return t;
  }
};

}  // namespace

namespace {

// XML 1.0 allows no control characters other than tab, newline and carriage return, not even
// as character references; tinyxml2 would decode "&#0;" and cut the text there.
bool control_references(const std::shared_ptr<const SourceFile>& source, Diagnostics& diags) {
  const std::string& t = source->text;
  int line = 1;
  size_t line_start = 0;
  for (size_t i = 0; i < t.size(); ++i) {
    if (t[i] == '\n') ++line, line_start = i + 1;
    if (t[i] != '&' || i + 2 >= t.size() || t[i + 1] != '#') continue;
    const bool hex = t[i + 2] == 'x' || t[i + 2] == 'X';
    size_t j = i + (hex ? 3 : 2);
    unsigned long v = 0;
    const size_t digits = j;
    while (j < t.size() &&
           (hex ? std::isxdigit((unsigned char)t[j]) : std::isdigit((unsigned char)t[j])) &&
           v < 0x110000)
      v = v * (hex ? 16 : 10) + unsigned(std::isdigit((unsigned char)t[j])
                                             ? t[j] - '0'
                                             : (std::tolower((unsigned char)t[j]) - 'a' + 10)),
      ++j;
    if (j == digits || j >= t.size() || t[j] != ';') continue;
    if ((v < 0x20 && v != 9 && v != 10 && v != 13) || v == 0x7f) {
      char code[16];
      std::snprintf(code, sizeof code, "U+%04lX", v);
      diags.error(Loc{source, line, int(i - line_start) + 1},
                  "XML character reference '" + t.substr(i, j + 1 - i) +
                      "' names the control character " + code + ", which XML 1.0 does not allow");
      return true;
    }
  }
  return false;
}

// DOCTYPE (and with it ENTITY) declarations and entity references other than XML's five:
// tinyxml2 keeps them as literal text, so "&x;" would become part of a value and a DTD's
// entities would never be what the author meant. r3dm-edit reads no DTD; both are errors at
// their position. Comments, CDATA sections and processing instructions are skipped.
bool declarations_or_entities(const std::shared_ptr<const SourceFile>& source, Diagnostics& diags) {
  const std::string& t = source->text;
  int line = 1;
  size_t line_start = 0;
  auto at = [&](size_t i) { return Loc{source, line, int(i - line_start) + 1}; };
  // Moves i past `end`, counting lines; false when `end` never comes (the parser reports it).
  auto skip_to = [&](size_t& i, const char* end) {
    const size_t e = t.find(end, i);
    const size_t stop = e == std::string::npos ? t.size() : e + std::strlen(end);
    for (; i < stop; ++i)
      if (t[i] == '\n') ++line, line_start = i + 1;
    return e != std::string::npos;
  };
  for (size_t i = 0; i < t.size();) {
    if (t.compare(i, 4, "<!--") == 0) {
      if (!skip_to(i, "-->")) return false;
    } else if (t.compare(i, 9, "<![CDATA[") == 0) {
      if (!skip_to(i, "]]>")) return false;
    } else if (t.compare(i, 2, "<?") == 0) {
      if (!skip_to(i, "?>")) return false;
    } else if (t.compare(i, 2, "<!") == 0) {
      diags.error(at(i),
                  "DOCTYPE and entity declarations are not allowed in a manifest (r3dm-edit "
                  "reads no DTD and expands no entities)");
      return true;
    } else if (t[i] == '&' && (i + 1 >= t.size() || t[i + 1] != '#')) {
      size_t j = i + 1;
      while (j < t.size() && j - i < 64 &&
             (std::isalnum(static_cast<unsigned char>(t[j])) || t[j] == '_' || t[j] == '-' ||
              t[j] == '.' || t[j] == ':'))
        ++j;
      const std::string name = t.substr(i + 1, j - i - 1);
      const bool known =
          j < t.size() && t[j] == ';' &&
          (name == "lt" || name == "gt" || name == "amp" || name == "apos" || name == "quot");
      if (!known) {
        diags.error(at(i), j < t.size() && t[j] == ';' && !name.empty()
                               ? "undefined entity '&" + name +
                                     ";' (XML manifests know only &lt; &gt; &amp; &apos; &quot; "
                                     "and character references)"
                               : std::string("a bare '&' (write &amp;)"));
        return true;
      }
      i = j;
    } else {
      if (t[i] == '\n') ++line, line_start = i + 1;
      ++i;
    }
  }
  return false;
}

// XML ends a line at CR LF, LF or a lone CR (XML 1.0, 2.11); tinyxml2 and the line index count
// LF only, so a file saved with CR alone (classic Mac OS) would be one line to them. The copy read
// instead has each lone CR as an LF: the same bytes otherwise, so positions are unchanged.
std::shared_ptr<const SourceFile> lone_cr_as_lf(std::shared_ptr<const SourceFile> source) {
  const std::string& t = source->text;
  bool lone = false;
  for (size_t i = 0; i < t.size() && !lone; ++i)
    lone = t[i] == '\r' && (i + 1 == t.size() || t[i + 1] != '\n');
  if (!lone) return source;
  auto copy = std::make_shared<SourceFile>();
  copy->path = source->path;
  copy->text = t;
  for (size_t i = 0; i < t.size(); ++i)
    if (t[i] == '\r' && (i + 1 == t.size() || t[i + 1] != '\n')) copy->text[i] = '\n';
  return copy;
}

}  // namespace

bool read_xml(std::shared_ptr<const SourceFile> source, SyntaxTree& out, Diagnostics& diags) {
  source = lone_cr_as_lf(std::move(source));
  out.source = source;
  out.syntax = "xml";
  if (control_references(source, diags)) return false;
  if (declarations_or_entities(source, diags)) return false;
  tinyxml2::XMLDocument doc(true, tinyxml2::PRESERVE_WHITESPACE);
  if (doc.Parse(source->text.c_str(), source->text.size()) != tinyxml2::XML_SUCCESS) {
    std::string what;
    switch (doc.ErrorID()) {
      case tinyxml2::XML_ERROR_MISMATCHED_ELEMENT:
        what = "an element is closed by the wrong end tag, or not closed";
        break;
      case tinyxml2::XML_ERROR_EMPTY_DOCUMENT:
        what = "the document is empty";
        break;
      case tinyxml2::XML_ERROR_PARSING_ATTRIBUTE:
        what = "malformed attribute (write name=\"value\")";
        break;
      case tinyxml2::XML_ERROR_PARSING_ELEMENT:
        what = "malformed element";
        break;
      case tinyxml2::XML_ERROR_PARSING_TEXT:
        what = "malformed text (escape < and & as &lt; and &amp;)";
        break;
      case tinyxml2::XML_ERROR_PARSING_COMMENT:
        what = "unterminated comment";
        break;
      case tinyxml2::XML_ERROR_PARSING_DECLARATION:
        what =
            "a declaration or processing instruction (<?...?>) that is not read: only the "
            "<?xml ...?> declaration, first in the file, is; remove the others";
        break;
      default:
        what = doc.ErrorName();
        break;
    }
    diags.error(Loc{source, std::max(doc.ErrorLineNum(), 1), 1}, "XML syntax: " + what);
    return false;
  }
  const XMLElement* root = doc.RootElement();
  if (!root || std::string(root->Name()) != "r3dm_edit") {
    diags.error(Loc{source, root ? root->GetLineNum() : 1, 1},
                std::string("the root element of an XML manifest is <r3dm_edit>, not <") +
                    (root ? root->Name() : "") + ">");
    return false;
  }
  Reader r{source, diags, &out.comments};
  for (const XMLNode* n = doc.FirstChild(); n; n = n->NextSibling())
    if (n->ToComment()) out.comments.push_back(Loc{source, n->GetLineNum(), 1});
  out.root = r.table(root, &manifest_decl());
  return true;
}

}  // namespace r3dm
