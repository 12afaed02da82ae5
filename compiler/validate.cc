#include "compiler/validate.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "compiler/crs.h"
#include "compiler/edits/edit_kind.h"
#include "compiler/manifest_decl.h"
#include "compiler/suggest.h"
#include "compiler/toml_reader.h"
#include "compiler/validate_context.h"
#include "compiler/writer.h"
#include "compiler/xml_reader.h"
#include "runtime/sha256.h"

namespace r3dm {

namespace fs = std::filesystem;

namespace {

std::string choices_text(const std::vector<std::string>& c) {
  std::string s;
  for (size_t i = 0; i < c.size(); ++i)
    s += (i ? (i + 1 == c.size() ? " or " : ", ") : "") + ("'" + c[i] + "'");
  return s;
}

// Text without control characters (bytes below 0x20 and DEL); UTF-8 beyond ASCII is fine.
bool printable(const std::string& s) {
  return std::none_of(s.begin(), s.end(),
                      [](char c) { return (unsigned char)c < 0x20 || c == 0x7f; });
}
std::string first_control(const std::string& s) {
  for (char c : s)
    if ((unsigned char)c < 0x20 || c == 0x7f) {
      char b[16];
      std::snprintf(b, sizeof b, "U+%04X", unsigned((unsigned char)c));
      return b;
    }
  return "";
}

// Text as a message may quote it: control characters as \uXXXX (a NUL would end the line).
std::string shown(const std::string& s) {
  std::string o;
  for (char c : s) {
    if ((unsigned char)c < 0x20 || c == 0x7f) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04X", unsigned((unsigned char)c));
      o += b;
    } else {
      o += c;
    }
  }
  return o;
}

bool valid_utf8(const std::string& s) {
  for (size_t i = 0; i < s.size();) {
    const unsigned char c = (unsigned char)s[i];
    const size_t n = c < 0x80 ? 1 : (c >> 5) == 6 ? 2 : (c >> 4) == 14 ? 3 : (c >> 3) == 30 ? 4 : 0;
    if (n == 0 || i + n > s.size()) return false;
    for (size_t k = 1; k < n; ++k)
      if (((unsigned char)s[i + k] >> 6) != 2) return false;
    i += n;
  }
  return true;
}

struct Checker {
  Diagnostics& diags;

  bool finite_number(const SNode& v, const std::string& what) {
    if (!v.is_number()) {
      diags.error(v.loc, what + " must be a number, not " + v.type_name());
      return false;
    }
    if (!std::isfinite(v.number)) {
      diags.error(v.loc, what + " must be a finite number");
      return false;
    }
    return true;
  }

  bool range(const SNode& v, const KeyDecl& k, const std::string& what) {
    if (v.number < k.min || v.number > k.max) {
      std::string bound = k.min == k.max      ? "be " + fmt(k.min)
                          : std::isinf(k.max) ? "be >= " + fmt(k.min)
                          : std::isinf(k.min) ? "be <= " + fmt(k.max)
                                              : "be between " + fmt(k.min) + " and " + fmt(k.max);
      diags.error(v.loc, what + " must " + bound + ", not " + fmt(v.number));
      return false;
    }
    return true;
  }
  static std::string fmt(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", v);
    return b;
  }

  void choice(const SNode& v, const KeyDecl& k, const std::string& what) {
    if (!v.is_string()) {
      diags.error(v.loc,
                  what + " must be one of " + choices_text(k.choices) + ", not " + v.type_name());
      return;
    }
    if (std::find(k.choices.begin(), k.choices.end(), v.str) != k.choices.end()) return;
    const std::string guess = suggest(v.str, k.choices);
    diags.error(v.loc, what + " must be one of " + choices_text(k.choices) + ", not '" +
                           shown(v.str) + "'" +
                           (guess.empty() ? "" : "; did you mean '" + guess + "'?"));
  }

  void points(const SNode& v, const std::string& what) {
    if (!v.is_array()) {
      diags.error(v.loc, what + " must be an array of [x, y] points, not " + v.type_name());
      return;
    }
    // One error per ring, at its first bad point, with how many more are like it: a ring of
    // 300 x, y, z points pasted from a 3-D export is one mistake, not 300.
    size_t bad = 0, first = 0;
    for (size_t i = 0; i < v.items.size(); ++i) {
      const SNode& p = v.items[i];
      const bool shape = p.is_array() && p.items.size() == 2;
      const bool numbers = shape && p.items[0].is_number() && p.items[1].is_number();
      if (numbers) continue;
      if (bad++ > 0) continue;
      first = i;
    }
    if (bad == 0) return;
    const SNode& p = v.items[first];
    const std::string more = more_like_it(bad, v.items.size(), "points");
    if (p.is_array() && p.items.size() == 2) {
      const SNode& c = p.items[0].is_number() ? p.items[1] : p.items[0];
      diags.error(c.loc,
                  what + ": coordinates must be numbers, not " + std::string(c.type_name()) + more);
      return;
    }
    std::string why = p.is_array() ? " (has " + std::to_string(p.items.size()) +
                                         (p.items.size() == 1 ? " value)" : " values)")
                                   : ", not " + std::string(p.type_name());
    if (p.is_array() && p.items.size() == 3)
      why += more + " (x, y, z from a 3-D export? a footprint is 2-D: drop the third value)";
    else
      why += more;
    diags.error(p.loc, what + ": point " + std::to_string(first + 1) + " must be [x, y]" + why);
  }

  void text(const SNode& v, const std::string& what) {
    if (!v.is_string())
      diags.error(v.loc, what + " must be a string, not " + v.type_name());
    else if (v.str.find('\0') != std::string::npos)
      diags.error(v.loc, what + " must not contain a NUL character");
    else if (!valid_utf8(v.str))
      diags.error(v.loc, what + " must be UTF-8 text (it holds bytes that are not)");
  }

  void position(const SNode& v, const KeyDecl& k, const std::string& what) {
    if (!v.is_array() || v.items.size() != 3) {
      diags.error(v.loc, what + " must be [x, y, z] (z a number or \"terrain\")");
      return;
    }
    finite_number(v.items[0], what + " x");
    finite_number(v.items[1], what + " y");
    if (v.items[2].is_string()) {
      if (v.items[2].str != "terrain")
        diags.error(v.items[2].loc,
                    what + " z must be a number or \"terrain\", not '" + v.items[2].str + "'");
    } else if (finite_number(v.items[2], what + " z")) {
      range(v.items[2], k, what + " z");
    }
  }

  void scale(const SNode& v, const KeyDecl& k, const std::string& what) {
    if (v.is_number()) {
      if (finite_number(v, what)) range(v, k, what);
    } else if (v.is_array() && v.items.size() == 3) {
      for (const SNode& c : v.items)
        if (finite_number(c, what + " factors")) range(c, k, what + " factors");
    } else {
      diags.error(v.loc, what + " must be a number or [sx, sy, sz]");
    }
  }

  void id(const SNode& v, const std::string& what) {
    if (!v.is_string() && v.type != SNode::Type::kInteger)
      diags.error(v.loc, what + " must be a string or an integer, not " + v.type_name());
    else if (v.is_string() && !printable(v.str))
      diags.error(v.loc, what + " must be printable text, without control characters (found " +
                             first_control(v.str) + ")");
  }

  void value(const SNode& v, const KeyDecl& k, const std::string& where) {
    const std::string what = "'" + k.name + "'";
    switch (k.type) {
      case KeyType::kString:
      case KeyType::kPath:
        text(v, what);
        break;
      case KeyType::kChoice:
        choice(v, k, what);
        break;
      case KeyType::kInteger:
        if (v.type != SNode::Type::kInteger)
          diags.error(v.loc, what + " must be an integer, not " + v.type_name());
        else
          range(v, k, what);
        break;
      case KeyType::kNumber:
      case KeyType::kLength:
        if (finite_number(v, what)) range(v, k, what);
        break;
      case KeyType::kBool:
        if (v.type != SNode::Type::kBool)
          diags.error(v.loc, what + " must be true or false, not " + v.type_name());
        break;
      case KeyType::kHeight:
        if (v.is_string())
          choice(v, k, what);
        else if (!v.is_number())
          diags.error(v.loc, what + " must be a number or one of " + choices_text(k.choices) +
                                 ", not " + v.type_name());
        else if (finite_number(v, what))
          range(v, k, what);
        break;
      case KeyType::kPosition:
        position(v, k, what);
        break;
      case KeyType::kScale:
        scale(v, k, what);
        break;
      case KeyType::kPoints:
        points(v, what);
        break;
      case KeyType::kRings:
        if (!v.is_array())
          diags.error(v.loc, what + " must be an array of rings, not " + v.type_name());
        else if (!v.items.empty() && v.items[0].is_array() && !v.items[0].items.empty() &&
                 v.items[0].items[0].is_number())
          diags.error(v.loc, what +
                                 " is a list of rings, each [[x, y], ...]: this is one ring "
                                 "of points (write " +
                                 k.name + " = [[[x, y], ...]])");
        else
          for (const SNode& r : v.items) points(r, what);
        break;
      case KeyType::kTable:
        if (!v.is_table())
          diags.error(v.loc, what + " must be a table, not " + v.type_name());
        else
          table(v, *k.table, where + "." + k.name);
        break;
      case KeyType::kBoolOrTable:
        if (v.is_table())
          table(v, *k.table, where + "." + k.name);
        else if (v.type != SNode::Type::kBool)
          diags.error(v.loc, what + " must be true, false or a table, not " + v.type_name());
        break;
      case KeyType::kId:
        id(v, what);
        break;
      case KeyType::kEdits:
        break;  // checked edit by edit
    }
  }

  // Unknown keys, missing required keys, and each value against its declaration.
  void table(const SNode& t, const TableDecl& decl, const std::string& where) {
    std::vector<std::string> suggested;  // a misspelt key is not also reported as missing
    for (const SNode& v : t.members) {
      const std::string& key = v.key;
      const KeyDecl* k = decl.find(key);
      if (!k) {
        const std::string guess = suggest(key, decl.names());
        suggested.push_back(guess);
        diags.error(v.key_loc, "unknown key '" + key + "' in " + where +
                                   (guess.empty() ? "; known keys: " + join(decl.names())
                                                  : "; did you mean '" + guess + "'?"));
        continue;
      }
      value(v, *k, where);
    }
    for (const KeyDecl& k : decl.keys)
      if (k.required && !t.get(k.name) &&
          std::find(suggested.begin(), suggested.end(), k.name) == suggested.end())
        diags.error(t.key_loc, where + " is missing required key '" + k.name + "' (" + k.doc + ")");
  }
  static std::string join(const std::vector<std::string>& v) {
    std::string s;
    for (const std::string& x : v) s += (s.empty() ? "" : ", ") + x;
    return s;
  }
};

}  // namespace

namespace {

// The top level: name, units, CRS, defaults; fills the context the edits are lowered in.
void top_level(const SNode& root, Manifest& m, ValidateContext& ctx, Diagnostics& diags) {
  if (const SNode* v = root.get("schema_version"); v && v->type == SNode::Type::kInteger)
    m.schema_version = v->integer;
  m.name = ctx.string(root, "name", "");
  m.description = ctx.string(root, "description", "");
  m.dataset = ctx.string(root, "dataset", "");
  m.units = ctx.string(root, "units", manifest_decl().key("units").def.word);
  ctx.length_factor = m.units == "ft" ? 0.3048 : m.units == "us-ft" ? 1200.0 / 3937.0 : 1.0;
  if (const SNode* c = root.get("crs"); c && c->is_string()) {
    ctx.crs_given = true;
    const CrsInfo info = describe_crs(c->str);
    if (info.refused) {
      diags.error(c->loc, "CRS '" + c->str + "' is not accepted: " + info.error +
                              "; use an EPSG code such as EPSG:3006+5613");
    } else if (!info.ok) {
      diags.error(c->loc, "unknown CRS '" + c->str + "' (PROJ: " + info.error +
                              "); use an EPSG code such as EPSG:3006+5613");
    } else {
      m.crs = c->str;
      ctx.crs = c->str;
      ctx.crs_valid = true;
      ctx.crs_geographic = info.geographic;
    }
  }
  if (const SNode* d = root.get("defaults"); d && d->is_table()) ctx.defaults = d;
}

// An edit's id: printable, usable in node and file names, unique.
void check_id(const SNode& t, std::map<std::string, const SNode*>& ids, Diagnostics& diags) {
  const SNode* id = t.get("id");
  if (!id || !id->is_string()) return;
  if (id->str.find('\0') != std::string::npos) {
    // reported with the key's type check
  } else if (!printable(id->str)) {
    diags.error(id->loc, "edit id must be printable text, without control characters (found " +
                             first_control(id->str) + ")");
  } else if (id->str.empty() || id->str.find_first_of(" /\\:") != std::string::npos) {
    diags.error(id->loc, "edit id '" + id->str +
                             "' must be non-empty, without spaces, slashes or colons (it names "
                             "nodes and files)");
  }
  auto [it, fresh] = ids.emplace(id->str, id);
  if (!fresh) {
    diags.error(id->loc, "duplicate edit id '" + id->str + "'");
    diags.note(it->second->loc, "first used here");
  }
}

// One edit table: its keys checked against its kind, then lowered. nullopt without a kind (only
// the common keys could be checked).
std::optional<Edit> one_edit(const SNode& t, size_t i, Checker& ck, ValidateContext& ctx,
                             Diagnostics& diags) {
  Edit e;
  e.index = i;
  e.loc = t.key_loc;
  e.id = ctx.string(t, "id", "");
  const std::string label =
      "edit " + (e.id.empty() ? "#" + std::to_string(i + 1) : "'" + e.id + "'");
  const EditKind* kind = find_edit_kind(ctx.string(t, "kind", ""));
  if (!kind) {
    TableDecl common{label, common_edit_keys()};
    for (const KeyDecl& k : common.keys)
      if (const SNode* v = t.get(k.name)) ck.value(*v, k, label);
    if (!t.get("kind")) {
      std::string names;
      for (const EditKind* k : edit_kinds()) names += (names.empty() ? "" : ", ") + k->name;
      diags.error(t.key_loc, label + " is missing required key 'kind' (one of " + names + ")");
    }
    if (!t.get("id")) diags.error(t.key_loc, label + " is missing required key 'id'");
    return std::nullopt;
  }
  ck.table(t, kind->table, label + " (" + kind->name + ")");
  e.enabled = ctx.boolean(t, "enabled", kind->table.key("enabled").def.boolean);
  e.note = ctx.string(t, "note", "");
  if (const SNode* o = t.get("order"); o && o->type == SNode::Type::kInteger) e.order = o->integer;
  kind->lower(t, ctx, e);
  return e;
}

}  // namespace

Manifest validate(const SyntaxTree& tree, const ValidateOptions& options, Diagnostics& diags) {
  Manifest m;
  m.path = tree.source ? tree.source->path : "";
  m.allow_outside_paths = options.allow_outside_paths;
  Checker ck{diags};
  const SNode& root = tree.root;
  ck.table(root, manifest_decl(), "the manifest");
  ValidateContext ctx{diags};
  ctx.manifest_dir = fs::path(m.path).parent_path().string();
  ctx.allow_outside_paths = options.allow_outside_paths;
  top_level(root, m, ctx, diags);
  const SNode* edits = root.get("edit");
  if (edits && !(edits->is_array() && std::all_of(edits->items.begin(), edits->items.end(),
                                                  [](const SNode& e) { return e.is_table(); }))) {
    diags.error(edits->key_loc,
                "'edit' must be a list of tables: write each edit as [[edit]] (TOML) or <edit> "
                "(XML)");
    edits = nullptr;
  }
  if (!edits || edits->items.empty()) {
    diags.warning(root.loc, "the manifest has no edits");
    return m;
  }
  std::map<std::string, const SNode*> ids;
  for (size_t i = 0; i < edits->items.size(); ++i) {
    check_id(edits->items[i], ids, diags);
    if (auto e = one_edit(edits->items[i], i, ck, ctx, diags)) m.edits.push_back(std::move(*e));
  }
  std::stable_sort(m.edits.begin(), m.edits.end(),
                   [](const Edit& x, const Edit& y) { return x.order < y.order; });
  return m;
}

bool check_types(const SyntaxTree& tree, Diagnostics& diags) {
  Checker ck{diags};
  ck.table(tree.root, manifest_decl(), "the manifest");
  const SNode* edits = tree.root.get("edit");
  if (!edits || !edits->is_array()) return !diags.has_errors();
  for (size_t i = 0; i < edits->items.size(); ++i) {
    const SNode& t = edits->items[i];
    const std::string label = "edit #" + std::to_string(i + 1);
    const SNode* k = t.is_table() ? t.get("kind") : nullptr;
    const EditKind* kind = k && k->is_string() ? find_edit_kind(k->str) : nullptr;
    if (!kind) {
      diags.error(t.key_loc,
                  label + " needs a known 'kind' (one of flatten, offset, model, patch)");
      continue;
    }
    ck.table(t, kind->table, label + " (" + kind->name + ")");
  }
  return !diags.has_errors();
}

bool parse_manifest_file(const std::string& path, SyntaxTree& tree, Diagnostics& diags) {
  std::string err;
  auto src = read_source(path, &err);
  if (!src) {
    diags.error(Loc{}, err);
    return false;
  }
  const std::string ext = fs::path(path).extension().string();
  // UTF-16 and UTF-32 (a byte-order mark, or NUL bytes between ASCII characters): said as such,
  // not as the syntax errors and garbage bytes a UTF-8 reader makes of them.
  const std::string& t = src->text;
  if (t.rfind("\xFF\xFE", 0) == 0 || t.rfind("\xFE\xFF", 0) == 0 ||
      t.find('\0') != std::string::npos) {
    diags.error(Loc{std::make_shared<SourceFile>(*src), 0, 0},  // (no line: it would be garbage)
                "the file is not UTF-8 (UTF-16 or UTF-32, or it holds NUL bytes): save the "
                "manifest as UTF-8");
    return false;
  }
  if (ext == ".toml") return read_toml(src, tree, diags);
  if (ext == ".xml") return read_xml(src, tree, diags);
  auto f = std::make_shared<SourceFile>(*src);
  diags.error(Loc{f, 0, 0}, "manifests end in .toml or .xml, not '" + ext + "'");
  return false;
}

bool load_manifest(const std::string& path, const ValidateOptions& options, Diagnostics& diags,
                   Manifest& out, SyntaxTree* tree_out) {
  SyntaxTree tree;
  if (!parse_manifest_file(path, tree, diags)) return false;
  out = validate(tree, options, diags);
  if (!diags.has_errors()) {
    // Content only: `dataset` says where the source is (its bytes are hashed on their own), so
    // "../ds", "../ds/" and an absolute path give the same hash, the same lock file.
    SyntaxTree content = tree;
    auto& m = content.root.members;
    m.erase(std::remove_if(m.begin(), m.end(), [](const SNode& n) { return n.key == "dataset"; }),
            m.end());
    out.canonical_sha256 = sha256_hex(write_toml(content));
  }
  if (tree_out) *tree_out = std::move(tree);
  return !diags.has_errors();
}

}  // namespace r3dm
