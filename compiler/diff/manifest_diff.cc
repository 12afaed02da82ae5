#include "compiler/diff/manifest_diff.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <memory>

#include "compiler/crs.h"
#include "compiler/diff/footprint_diff.h"
#include "compiler/edits/edit_kind.h"
#include "compiler/footprint.h"
#include "compiler/toml_reader.h"
#include "compiler/validate.h"
#include "compiler/validate_context.h"
#include "compiler/writer.h"
#include "runtime/json.h"
#include "runtime/model_io.h"
#include "runtime/sha256.h"

namespace r3dm {

namespace fs = std::filesystem;

const char* status_name(EditStatus s) {
  switch (s) {
    case EditStatus::kAdded:
      return "added";
    case EditStatus::kRemoved:
      return "removed";
    case EditStatus::kChanged:
      return "changed";
    case EditStatus::kUnchanged:
      return "unchanged";
    case EditStatus::kReordered:
      return "reordered";
  }
  return "?";
}

size_t ManifestDiff::count(EditStatus s) const {
  return size_t(
      std::count_if(edits.begin(), edits.end(), [s](const EditDiff& e) { return e.status == s; }));
}

bool ManifestDiff::empty() const {
  return manifest_changes.empty() && count(EditStatus::kUnchanged) == edits.size();
}

namespace {

// One manifest in canonical form: the tree fmt would write, read back, so that every spelling
// of the same content gives the same nodes.
struct Side {
  ManifestSide names;
  SyntaxTree original;  // for positions of the edits as written
  SyntaxTree canonical;
  Manifest model;   // validated from the canonical tree (application order, ids)
  std::string dir;  // the manifest's folder, for path keys
};

struct Entry {
  const SNode* node = nullptr;
  const KeyDecl* decl = nullptr;
};
using Flat = std::map<std::string, Entry>;

// A value in canonical TOML spelling; point lists summarised (their geometry is compared as
// footprints, and a reviewer does not read coordinates).
std::string value_text(const SNode& v, const KeyDecl* k) {
  if (k && (k->type == KeyType::kPoints || k->type == KeyType::kRings) && v.is_array())
    return "[" + std::to_string(v.items.size()) +
           (k->type == KeyType::kPoints ? " points]" : " rings]");
  switch (v.type) {
    case SNode::Type::kString:
      return JsonWriter::quote(v.str, true);
    case SNode::Type::kBool:
      return v.boolean ? "true" : "false";
    case SNode::Type::kInteger:
      return std::to_string(v.integer);
    case SNode::Type::kFloat:
      return format_float(v.number);
    case SNode::Type::kDateTime:
      return v.str;
    case SNode::Type::kArray: {
      std::string s = "[";
      for (size_t i = 0; i < v.items.size(); ++i)
        s += (i ? ", " : "") + value_text(v.items[i], nullptr);
      return s + "]";
    }
    case SNode::Type::kTable:
      return "{}";
  }
  return "";
}

// Every declared leaf key of a table by dotted path; sub-tables are followed.
void flatten(const SNode& t, const TableDecl& decl, const std::string& prefix, Flat& out) {
  for (const SNode& v : t.members) {
    const KeyDecl* k = decl.find(v.key);
    if (!k || k->type == KeyType::kEdits) continue;
    const std::string path = prefix + v.key;
    if (k->table && v.is_table())
      flatten(v, *k->table, path + ".", out);
    else
      out[path] = {&v, k};
  }
}

// An edit's effective keys: its own, plus the defaults its kind declares and it does not set
// (changing a default changes every edit that inherits it), plus the manifest's `crs` and
// `units` (`root`, when given), which every edit's coordinates and lengths are read in: a
// change of either moves or scales every edit ("units (unset) -> "ft""; units "m" is unset).
Flat edit_keys(const SNode& edit, const SNode* defaults, const SNode* root = nullptr) {
  Flat out;
  const SNode* kind = edit.get("kind");
  const EditKind* k = kind && kind->is_string() ? find_edit_kind(kind->str) : nullptr;
  if (!k) return out;
  flatten(edit, k->table, "", out);
  out.erase("id");
  if (defaults)
    for (const SNode& d : defaults->members)
      if (const KeyDecl* decl = k->table.find(d.key); decl && !edit.get(d.key))
        out.emplace(d.key, Entry{&d, decl});
  for (const char* key : {"crs", "units"})
    if (const SNode* v = root ? root->get(key) : nullptr)
      if (const KeyDecl* decl = manifest_decl().find(key);
          decl && !(v->is_string() && decl->def.type == KeyDefault::Type::kWord &&
                    v->str == decl->def.word))
        out.emplace(std::string("manifest ") + key, Entry{v, decl});
  return out;
}

// Point lists are left out with `geometry` false: two versions of an edit compare their
// footprints' geometry instead (compare_footprints_of), where a moved vertex is a change and an
// optional closing point is not.
std::vector<KeyChange> compare_flat(const Flat& a, const Flat& b, bool geometry = true) {
  std::vector<KeyChange> out;
  std::map<std::string, std::pair<std::string, std::string>> all;
  auto listed = [&](const Entry& e) {
    return geometry || !e.decl ||
           (e.decl->type != KeyType::kPoints && e.decl->type != KeyType::kRings);
  };
  for (const auto& [key, e] : a)
    if (listed(e)) all[key].first = value_text(*e.node, e.decl);
  for (const auto& [key, e] : b)
    if (listed(e)) all[key].second = value_text(*e.node, e.decl);
  for (const auto& [key, v] : all)
    if (v.first != v.second) out.push_back({key, v.first, v.second});
  return out;
}

// An added or removed edit's keys: its kind is already in its header.
Flat without_kind(Flat f) {
  f.erase("kind");
  return f;
}

bool load_side(const ManifestSide& names, Diagnostics& diags, Side& s) {
  s.names = names;
  if (!load_manifest(names.path, ValidateOptions{}, diags, s.model, &s.original)) return false;
  auto src = std::make_shared<SourceFile>();
  src->path = names.path;  // same folder: path keys resolve as in the original
  src->text = write_toml(s.original);
  Diagnostics quiet;  // the canonical form of a valid manifest is valid
  if (!read_toml(src, s.canonical, quiet)) return false;
  s.model = validate(s.canonical, ValidateOptions{}, quiet);
  s.dir = fs::path(names.path).parent_path().string();
  return !quiet.has_errors();
}

const SNode& edit_node(const SyntaxTree& t, size_t index) {
  return t.root.get("edit")->items[index];
}

std::string where(const Side& s, size_t index) {
  const SNode* edits = s.original.root.get("edit");
  if (!edits || index >= edits->items.size()) return s.names.label;
  const Loc& l = edits->items[index].key_loc;
  return s.names.label + ":" + std::to_string(l.line) + ":" + std::to_string(char_column(l));
}

// The footprint's polygons in the manifest's CRS; "" or why not.
std::string footprint_polygons(const SNode& table, const Side& s, std::vector<Polygon>& out) {
  Diagnostics d;
  ValidateContext ctx{d};
  ctx.manifest_dir = s.dir;
  ctx.crs = s.model.crs;
  ctx.crs_valid = ctx.crs_given = !s.model.crs.empty();
  ctx.crs_geographic = ctx.crs_valid && describe_crs(s.model.crs).geographic;
  Footprint fp;
  if (!read_footprint(table, ctx, fp)) return "the footprint does not read";
  out = fp.polygons;
  if (fp.crs.empty() || fp.crs == s.model.crs || s.model.crs.empty()) return "";
  std::string err;
  auto t = CrsTransform::create(fp.crs, s.model.crs, &err);
  if (!t) return "no transformation from " + fp.crs + " to " + s.model.crs + ": " + err;
  for (Polygon& p : out) {
    auto move = [&](Ring& r) {
      std::vector<std::array<double, 3>> xyz;
      for (const Point2& q : r) xyz.push_back({q[0], q[1], 0});
      if (!t->apply(xyz, &err)) return false;
      for (size_t i = 0; i < r.size(); ++i) r[i] = {xyz[i][0], xyz[i][1]};
      return true;
    };
    if (!move(p.outer)) return err;
    for (Ring& h : p.holes)
      if (!move(h)) return err;
  }
  return "";
}

// Members declared as footprint tables (by the edit kind's declarations), by key.
std::map<std::string, const SNode*> footprint_tables(const SNode* edit) {
  std::map<std::string, const SNode*> out;
  const SNode* kind = edit ? edit->get("kind") : nullptr;
  const EditKind* k = kind && kind->is_string() ? find_edit_kind(kind->str) : nullptr;
  if (!k) return out;
  for (const SNode& v : edit->members)
    if (const KeyDecl* d = k->table.find(v.key); d && d->table == &footprint_decl() && v.is_table())
      out[v.key] = &v;
  return out;
}

void compare_footprints_of(const SNode* a, const Side* sa, const SNode* b, const Side* sb,
                           EditDiff& d) {
  auto fa = footprint_tables(a), fb = footprint_tables(b);
  std::map<std::string, int> keys;
  for (const auto& [k, v] : fa) keys[k] |= 1;
  for (const auto& [k, v] : fb) keys[k] |= 2;
  for (const auto& [key, sides] : keys) {
    FootprintChange f;
    f.key = key;
    f.has_old = sides & 1;
    f.has_new = sides & 2;
    std::vector<Polygon> pa, pb;
    if (f.has_old) f.error = footprint_polygons(*fa[key], *sa, pa);
    if (f.has_new && f.error.empty()) f.error = footprint_polygons(*fb[key], *sb, pb);
    const FootprintMetrics m = compare_footprints(pa, pb);
    f.area_old = m.area_old, f.area_new = m.area_new;
    f.vertices_old = m.vertices_old, f.vertices_new = m.vertices_new;
    f.vertices_added = m.vertices_added, f.vertices_removed = m.vertices_removed;
    f.hausdorff = m.hausdorff;
    const bool same = f.has_old && f.has_new && f.error.empty() && m.hausdorff <= 1e-6 &&
                      m.vertices_added == 0 && m.vertices_removed == 0;
    if (!same) d.footprints.push_back(f);
  }
}

// Path keys by content: a GeoJSON or model changed in place changes its edit. A model's
// material libraries and textures are its content too, each shown as "source reads:
// tex/wall.png: content changed" (a texture changed in place changes the build).
void compare_files(const Flat& a, const Side* sa, const Flat& b, const Side* sb, EditDiff& d) {
  std::map<std::string, FileChange> files;
  auto add = [&](const Flat& f, const Side* s, bool is_new) {
    auto one = [&](const std::string& at, const std::string& key, const std::string& shown,
                   const fs::path& file) {
      FileChange& c = files[at];
      c.key = key;
      (is_new ? c.new_path : c.old_path) = shown;
      (is_new ? c.new_sha256 : c.old_sha256) = sha256_file(file);
    };
    for (const auto& [key, e] : f) {
      if (e.decl->type != KeyType::kPath || !e.node->is_string()) continue;
      const fs::path file = fs::path(s->dir) / e.node->str;
      one(key, key, e.node->str, file);
      for (const auto& [name, real] : model_side_files(file.string()))
        one(key + " reads " + name, key + " reads", name, real);
    }
  };
  if (sa) add(a, sa, false);
  if (sb) add(b, sb, true);
  for (auto& [key, c] : files) {
    c.content_changed = c.old_sha256 != c.new_sha256;
    if (c.content_changed || c.old_path != c.new_path) d.files.push_back(c);
  }
}

// Edits whose place in the application order changed: the common edits outside one longest
// increasing run of old positions taken in new order (the fewest moves that explain it).
std::vector<bool> moved_edits(const std::vector<size_t>& old_pos) {
  // Patience sorting, O(n log n): tails[k] ends the best increasing run of length k + 1.
  const size_t n = old_pos.size();
  std::vector<size_t> tails, prev(n, n);
  for (size_t i = 0; i < n; ++i) {
    const auto at = std::lower_bound(tails.begin(), tails.end(), i,
                                     [&](size_t t, size_t) { return old_pos[t] < old_pos[i]; });
    if (at != tails.begin()) prev[i] = *(at - 1);
    if (at == tails.end())
      tails.push_back(i);
    else
      *at = i;
  }
  std::vector<bool> moved(n, true);
  for (size_t i = tails.empty() ? n : tails.back(); i < n; i = prev[i]) moved[i] = false;
  return moved;
}

void diff_edits(const Side& a, const Side& b, ManifestDiff& out) {
  const SNode* da = a.canonical.root.get("defaults");
  const SNode* db = b.canonical.root.get("defaults");
  std::map<std::string, size_t> old_index;  // id -> position in a.model.edits
  for (size_t i = 0; i < a.model.edits.size(); ++i) old_index[a.model.edits[i].id] = i;
  std::vector<size_t> common_old;  // old positions of common edits, in new order
  std::vector<size_t> common_out;  // their place in out.edits
  for (const Edit& e : b.model.edits) {
    EditDiff d;
    d.id = e.id, d.kind = e.kind();
    d.new_where = where(b, e.index);
    const SNode& nb = edit_node(b.canonical, e.index);
    const auto it = old_index.find(e.id);
    // (The manifest's crs and units count for an edit compared with its old self; an added one
    // lists its own keys.)
    const bool common = it != old_index.end();
    const Flat fb = edit_keys(nb, db, common ? &b.canonical.root : nullptr);
    if (!common) {
      d.status = EditStatus::kAdded;
      d.changes = compare_flat({}, without_kind(fb));
      compare_files({}, nullptr, fb, &b, d);
      compare_footprints_of(nullptr, nullptr, &nb, &b, d);
    } else {
      const Edit& o = a.model.edits[it->second];
      d.old_where = where(a, o.index);
      const SNode& na = edit_node(a.canonical, o.index);
      const Flat fa = edit_keys(na, da, &a.canonical.root);
      d.changes = compare_flat(fa, fb, false);
      compare_files(fa, &a, fb, &b, d);
      compare_footprints_of(&na, &a, &nb, &b, d);
      const bool files_changed = std::any_of(d.files.begin(), d.files.end(),
                                             [](const FileChange& f) { return f.content_changed; });
      d.status = d.changes.empty() && !files_changed && d.footprints.empty()
                     ? EditStatus::kUnchanged
                     : EditStatus::kChanged;
      common_old.push_back(it->second);
      common_out.push_back(out.edits.size());
    }
    out.edits.push_back(std::move(d));
  }
  const std::vector<bool> moved = moved_edits(common_old);
  for (size_t i = 0; i < moved.size(); ++i) {
    EditDiff& d = out.edits[common_out[i]];
    d.moved = moved[i];
    if (moved[i] && d.status == EditStatus::kUnchanged) d.status = EditStatus::kReordered;
  }
  std::map<std::string, bool> in_new;
  for (const Edit& e : b.model.edits) in_new[e.id] = true;
  for (const Edit& e : a.model.edits) {
    if (in_new.count(e.id)) continue;
    EditDiff d;
    d.id = e.id, d.kind = e.kind(), d.status = EditStatus::kRemoved;
    d.old_where = where(a, e.index);
    const SNode& na = edit_node(a.canonical, e.index);
    const Flat fa = edit_keys(na, da);
    d.changes = compare_flat(without_kind(fa), {});
    compare_files(fa, &a, {}, nullptr, d);
    compare_footprints_of(&na, &a, nullptr, nullptr, d);
    out.edits.push_back(std::move(d));
  }
}

}  // namespace

std::map<std::string, std::string> manifest_input_files(const SyntaxTree& tree) {
  std::map<std::string, std::string> out;
  const SNode* edits = tree.root.get("edit");
  if (!edits || !tree.source) return out;
  const fs::path dir = fs::path(tree.source->path).parent_path();
  for (const SNode& e : edits->items)
    for (const auto& [key, entry] : edit_keys(e, nullptr))
      if (entry.decl->type == KeyType::kPath && entry.node->is_string()) {
        const std::string file = (dir / entry.node->str).lexically_normal().string();
        out[entry.node->str] = file;
        // A model's material libraries and textures, by name: a review names the one that
        // changed ("input file m/box.obj reads wall.png changed").
        for (const auto& [name, real] : model_side_files(file))
          out[entry.node->str + " reads " + name] = real;
      }
  return out;
}

bool diff_manifests(const ManifestSide& old_side, const ManifestSide& new_side, Diagnostics& diags,
                    ManifestDiff& out) {
  Side a, b;
  const bool ok_a = load_side(old_side, diags, a);
  const bool ok_b = load_side(new_side, diags, b);
  if (!ok_a || !ok_b) return false;
  out = ManifestDiff{};
  out.old_label = old_side.label;
  out.new_label = new_side.label;
  Flat ma, mb;
  flatten(a.canonical.root, manifest_decl(), "", ma);
  flatten(b.canonical.root, manifest_decl(), "", mb);
  out.manifest_changes = compare_flat(ma, mb);
  diff_edits(a, b, out);
  return true;
}

}  // namespace r3dm
