#include "compiler/toml_reader.h"

#define TOML_EXCEPTIONS 1
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace r3dm {

namespace {

// (toml++ counts a column in code points; a Loc's counts bytes.)
Loc loc_of(const std::shared_ptr<const SourceFile>& f, const toml::source_region& r) {
  const int line = int(r.begin.line), col = int(r.begin.column);
  return Loc{f, line, line > 0 && col > 0 ? byte_column(f->line_text(line), col) : col};
}

SNode convert(const toml::node& n, const std::shared_ptr<const SourceFile>& f) {
  SNode s;
  s.loc = loc_of(f, n.source());
  s.key_loc = s.loc;
  if (const toml::table* t = n.as_table()) {
    s.type = SNode::Type::kTable;
    for (auto&& [k, v] : *t) {
      SNode m = convert(v, f);
      m.key_loc = loc_of(f, k.source());
      if (m.key_loc.line == 0) m.key_loc = m.loc;
      m.key = std::string(k.str());
      s.members.push_back(std::move(m));
    }
    // toml++ keeps keys sorted; restore source order so diagnostics and fmt follow the file.
    std::stable_sort(s.members.begin(), s.members.end(), [](const auto& a, const auto& b) {
      return std::make_pair(a.key_loc.line, a.key_loc.col) <
             std::make_pair(b.key_loc.line, b.key_loc.col);
    });
  } else if (const toml::array* a = n.as_array()) {
    s.type = SNode::Type::kArray;
    for (const toml::node& v : *a) s.items.push_back(convert(v, f));
  } else if (auto v = n.value_exact<std::string>()) {
    s.type = SNode::Type::kString;
    s.str = *v;
  } else if (auto i = n.value_exact<int64_t>()) {
    s.type = SNode::Type::kInteger;
    s.integer = *i;
    s.number = double(*i);
  } else if (auto d = n.value_exact<double>()) {
    s.type = SNode::Type::kFloat;
    s.number = *d;
  } else if (auto b = n.value_exact<bool>()) {
    s.type = SNode::Type::kBool;
    s.boolean = *b;
  } else {
    // Dates and times: no manifest key takes them; keep the text so validation can say so.
    s.type = SNode::Type::kDateTime;
    std::ostringstream o;
    if (const auto* dv = n.as_date())
      o << dv->get();
    else if (const auto* tv = n.as_time())
      o << tv->get();
    else if (const auto* dt = n.as_date_time())
      o << dt->get();
    s.str = o.str();
  }
  return s;
}

// Comment positions: '#' outside strings. TOML strings cannot span lines except the
// triple-quoted forms, which are tracked here.
std::vector<Loc> find_comments(const std::shared_ptr<const SourceFile>& f) {
  std::vector<Loc> out;
  const std::string& t = f->text;
  int line = 1, col = 1;
  enum { kNone, kBasic, kLiteral, kMlBasic, kMlLiteral } st = kNone;
  for (size_t i = 0; i < t.size(); ++i, ++col) {
    const char c = t[i];
    if (c == '\n') {
      ++line, col = 0;
      if (st == kBasic || st == kLiteral) st = kNone;  // unterminated: the parser reports it
      continue;
    }
    switch (st) {
      case kNone:
        if (c == '#') {
          out.push_back({f, line, col});
          while (i + 1 < t.size() && t[i + 1] != '\n') ++i, ++col;
        } else if (t.compare(i, 3, "\"\"\"") == 0)
          st = kMlBasic, i += 2, col += 2;
        else if (t.compare(i, 3, "'''") == 0)
          st = kMlLiteral, i += 2, col += 2;
        else if (c == '"')
          st = kBasic;
        else if (c == '\'')
          st = kLiteral;
        break;
      case kBasic:
        if (c == '\\')
          ++i, ++col;
        else if (c == '"')
          st = kNone;
        break;
      case kLiteral:
        if (c == '\'') st = kNone;
        break;
      case kMlBasic:
        if (c == '\\')
          ++i, ++col;
        else if (t.compare(i, 3, "\"\"\"") == 0)
          st = kNone, i += 2, col += 2;
        break;
      case kMlLiteral:
        if (t.compare(i, 3, "'''") == 0) st = kNone, i += 2, col += 2;
        break;
    }
  }
  return out;
}

}  // namespace

bool read_toml(std::shared_ptr<const SourceFile> source, SyntaxTree& out, Diagnostics& diags) {
  out.source = source;
  out.syntax = "toml";
  try {
    toml::table t = toml::parse(std::string_view(source->text), std::string_view(source->path));
    out.root = convert(t, source);
    out.root.loc = out.root.key_loc = Loc{source, 1, 1};
  } catch (const toml::parse_error& e) {
    const Loc at = loc_of(source, e.source());
    std::string what(e.description());
    // toml++ reads an unclosed string up to the newline and then complains about the newline.
    const std::string line = source->line_text(at.line);
    if (what.find("control characters") != std::string::npos && at.col >= int(line.size()) &&
        line.find_first_of("\"'") != std::string::npos)
      what =
          "unclosed string: the closing quote is missing before the end of the line (a basic or "
          "literal "
          "string must end on the line it starts; use \"\"\" for text over several lines)";
    diags.error(at, "TOML syntax: " + what);
    return false;
  }
  out.comments = find_comments(source);
  return true;
}

}  // namespace r3dm
