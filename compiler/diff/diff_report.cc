#include "compiler/diff/diff_report.h"

#include <algorithm>
#include <cctype>
#include <cstdio>

#include "runtime/dataset.h"
#include "runtime/json.h"

namespace r3dm {

namespace {

const char* sign(EditStatus s) {
  switch (s) {
    case EditStatus::kAdded:
      return "+";
    case EditStatus::kRemoved:
      return "-";
    case EditStatus::kChanged:
      return "~";
    case EditStatus::kReordered:
      return "^";
    case EditStatus::kUnchanged:
      return " ";
  }
  return "?";
}

std::string fixed(double v, int decimals) { return format_fixed(v, decimals); }

std::string signed_fixed(double v, int decimals) {
  return (v >= 0 ? "+" : "") + format_fixed(v, decimals);
}

std::string short_sha(const std::string& s) { return s.empty() ? "(none)" : s.substr(0, 12); }

std::string file_text(const FileChange& f) {
  if (f.old_path.empty()) return "new file " + f.new_path + " (" + short_sha(f.new_sha256) + ")";
  if (f.new_path.empty()) return "no longer reads " + f.old_path;
  std::string s = f.old_path == f.new_path ? f.new_path : f.old_path + " -> " + f.new_path;
  return s + (f.content_changed ? ": content changed (" + short_sha(f.old_sha256) + " -> " +
                                      short_sha(f.new_sha256) + ")"
                                : ": same content");
}

bool has_pictures(const EditDiff& e) {
  return e.status == EditStatus::kAdded || e.status == EditStatus::kChanged ||
         e.status == EditStatus::kReordered;
}

const EditEffect* effect_of(const ReportOptions& o, const EditDiff& e) {
  if (!o.effects) return nullptr;
  const auto it = o.effects->find(e.id);
  return it == o.effects->end() ? nullptr : &it->second;
}

std::string either(const std::string& v) { return v.empty() ? "(none)" : v; }

std::string level_text(const LevelEffect& l) {
  return "level " + std::to_string(l.level) + ": " + std::to_string(l.tiles_old) + " -> " +
         std::to_string(l.tiles_new) + " tiles (+" + std::to_string(l.tiles_added) + " -" +
         std::to_string(l.tiles_removed) + "), " + std::to_string(l.files_old) + " -> " +
         std::to_string(l.files_new) + " files (+" + std::to_string(l.files_added) + " -" +
         std::to_string(l.files_removed) + ")";
}

void effect_text(std::string& s, const EditEffect& f) {
  for (const ParamChange& p : f.parameters)
    s += "    resolved " + p.key + "  " + either(p.old_value) + " -> " + either(p.new_value) + "\n";
  for (const LevelEffect& l : f.levels) s += "    " + level_text(l) + "\n";
  s += "    ground: " + ground_text(f.ground) + "\n";
}

}  // namespace

std::string footprint_text(const FootprintChange& f) {
  if (!f.error.empty()) return f.error;
  if (!f.has_old)
    return "area " + fixed(f.area_new, 1) + ", " + std::to_string(f.vertices_new) + " vertices";
  if (!f.has_new)
    return "area " + fixed(f.area_old, 1) + ", " + std::to_string(f.vertices_old) + " vertices";
  return "area " + fixed(f.area_old, 1) + " -> " + fixed(f.area_new, 1) + " (" +
         signed_fixed(f.area_new - f.area_old, 1) + "), " + std::to_string(f.vertices_old) +
         " -> " + std::to_string(f.vertices_new) + " vertices (+" +
         std::to_string(f.vertices_added) + " -" + std::to_string(f.vertices_removed) +
         "), outline moved up to " + fixed(f.hausdorff, 2);
}

std::string ground_text(const GroundEffect& g) {
  if (!g.error.empty()) return "not measured: " + g.error;
  if (!g.measured) return "not measured";
  return std::to_string(g.tiles) + " finest tile(s): " + fixed(g.area_changed, 1) +
         " m² changed, cut " + fixed(g.cut, 1) + " m³, fill " + fixed(g.fill, 1) +
         " m³, largest |dz| " + fixed(g.max_abs_dz, 2) + " m";
}

std::string diff_total(const ManifestDiff& d) {
  return std::to_string(d.count(EditStatus::kAdded)) + " added, " +
         std::to_string(d.count(EditStatus::kChanged)) + " changed, " +
         std::to_string(d.count(EditStatus::kRemoved)) + " removed, " +
         std::to_string(d.count(EditStatus::kReordered)) + " reordered, " +
         std::to_string(d.count(EditStatus::kUnchanged)) + " unchanged";
}

std::string diff_text(const ManifestDiff& d, const ReportOptions& o) {
  std::string s = "r3dm-edit diff " + d.old_label + " -> " + d.new_label + "\n";
  if (!d.manifest_changes.empty()) {
    s += "\n~ manifest\n";
    for (const KeyChange& c : d.manifest_changes)
      s += "    " + c.key + "  " + (c.old_value.empty() ? "(unset)" : c.old_value) + " -> " +
           (c.new_value.empty() ? "(unset)" : c.new_value) + "\n";
  }
  for (const EditDiff& e : d.edits) {
    if (e.status == EditStatus::kUnchanged) continue;
    const EditEffect* f = effect_of(o, e);
    s += "\n" + std::string(sign(e.status)) + " " + e.id + "  " + e.kind;
    if (f)
      s += "  (" + std::to_string(e.status == EditStatus::kRemoved ? f->files_old : f->files_new) +
           " files)";
    if (e.moved) s += "  (moved in the application order)";
    s += "\n";
    for (const KeyChange& c : e.changes) {
      if (e.status == EditStatus::kAdded)
        s += "    " + c.key + " = " + c.new_value + "\n";
      else if (e.status == EditStatus::kRemoved)
        s += "    " + c.key + " = " + c.old_value + "\n";
      else
        s += "    " + c.key + "  " + (c.old_value.empty() ? "(unset)" : c.old_value) + " -> " +
             (c.new_value.empty() ? "(unset)" : c.new_value) + "\n";
    }
    for (const FootprintChange& p : e.footprints)
      s += "    " + p.key + ": " + footprint_text(p) + "\n";
    for (const FileChange& c : e.files) s += "    " + c.key + ": " + file_text(c) + "\n";
    if (f) effect_text(s, *f);
    if (!o.images.empty() && has_pictures(e))
      s += "    pictures: " + o.images + "/" + e.id + "-{before,after,dz}.png\n";
  }
  return s + "\n" + (d.empty() ? "No changes. " : "") + "Edits: " + diff_total(d) + ".\n";
}

namespace {

void json_change(JsonWriter& j, const KeyChange& c) {
  j.begin_object().key("key").value(c.key).key("old");
  c.old_value.empty() ? j.null() : j.value(c.old_value);
  j.key("new");
  c.new_value.empty() ? j.null() : j.value(c.new_value);
  j.end_object();
}

void json_footprint(JsonWriter& j, const FootprintChange& f) {
  j.begin_object().key("key").value(f.key);
  j.key("area_old");
  f.has_old ? j.value(f.area_old, 3) : j.null();
  j.key("area_new");
  f.has_new ? j.value(f.area_new, 3) : j.null();
  j.key("vertices_old").value(f.vertices_old).key("vertices_new").value(f.vertices_new);
  j.key("vertices_added").value(f.vertices_added).key("vertices_removed").value(f.vertices_removed);
  j.key("hausdorff");
  f.has_old&& f.has_new ? j.value(f.hausdorff, 3) : j.null();
  j.key("error");
  f.error.empty() ? j.null() : j.value(f.error);
  j.end_object();
}

void json_file(JsonWriter& j, const FileChange& f) {
  j.begin_object().key("key").value(f.key);
  for (auto [k, v] : {std::pair{"old_path", &f.old_path},
                      {"new_path", &f.new_path},
                      {"old_sha256", &f.old_sha256},
                      {"new_sha256", &f.new_sha256}}) {
    j.key(k);
    v->empty() ? j.null() : j.value(*v);
  }
  j.key("content_changed").value(f.content_changed).end_object();
}

void json_effect(JsonWriter& j, const EditEffect& f) {
  j.begin_object().key("parameters").begin_array();
  for (const ParamChange& p : f.parameters) json_change(j, {p.key, p.old_value, p.new_value});
  j.end_array().key("levels").begin_array();
  for (const LevelEffect& l : f.levels) {
    j.begin_object().key("level").value(l.level);
    j.key("tiles_old").value(l.tiles_old).key("tiles_new").value(l.tiles_new);
    j.key("tiles_added").value(l.tiles_added).key("tiles_removed").value(l.tiles_removed);
    j.key("files_old").value(l.files_old).key("files_new").value(l.files_new);
    j.key("files_added").value(l.files_added).key("files_removed").value(l.files_removed);
    j.end_object();
  }
  j.end_array().key("files_old").value(f.files_old).key("files_new").value(f.files_new);
  const GroundEffect& g = f.ground;
  j.key("ground").begin_object().key("measured").value(g.measured).key("tiles").value(g.tiles);
  j.key("area_changed").value(g.area_changed, 3).key("cut").value(g.cut, 3);
  j.key("fill").value(g.fill, 3).key("max_abs_dz").value(g.max_abs_dz, 4).key("error");
  g.error.empty() ? j.null() : j.value(g.error);
  j.end_object().end_object();
}

void json_edit(JsonWriter& j, const EditDiff& e, const ReportOptions& o) {
  j.begin_object().key("id").value(e.id).key("kind").value(e.kind);
  j.key("status").value(status_name(e.status)).key("moved").value(e.moved);
  j.key("old_where");
  e.old_where.empty() ? j.null() : j.value(e.old_where);
  j.key("new_where");
  e.new_where.empty() ? j.null() : j.value(e.new_where);
  j.key("changes").begin_array();
  for (const KeyChange& c : e.changes) json_change(j, c);
  j.end_array().key("footprints").begin_array();
  for (const FootprintChange& f : e.footprints) json_footprint(j, f);
  j.end_array().key("files").begin_array();
  for (const FileChange& f : e.files) json_file(j, f);
  j.end_array().key("effect");
  if (const EditEffect* f = effect_of(o, e))
    json_effect(j, *f);
  else
    j.null();
  j.key("images");
  if (o.images.empty() || !has_pictures(e)) {
    j.null();
  } else {
    j.begin_object();
    for (const char* k : {"before", "after", "dz"})
      j.key(k).value(o.images + "/" + e.id + "-" + k + ".png");
    j.end_object();
  }
  j.end_object();
}

}  // namespace

std::string diff_json(const ManifestDiff& d, const ReportOptions& o) {
  JsonWriter j;
  j.begin_object().key("format").value("r3dm-edit diff").key("version").value(1);
  j.key("old").value(d.old_label).key("new").value(d.new_label);
  j.key("summary").begin_object();
  for (EditStatus s : {EditStatus::kAdded, EditStatus::kChanged, EditStatus::kRemoved,
                       EditStatus::kReordered, EditStatus::kUnchanged})
    j.key(status_name(s)).value(d.count(s));
  j.end_object().key("manifest_changes").begin_array();
  for (const KeyChange& c : d.manifest_changes) json_change(j, c);
  j.end_array().key("edits").begin_array();
  for (const EditDiff& e : d.edits) json_edit(j, e, o);
  j.end_array().end_object();
  return j.str() + "\n";
}

namespace {

// A Markdown code span of `s` (CommonMark): fenced by one backtick more than the longest run of
// backticks in it, so that nothing in a note or a path ends it and reaches the pull request's
// comment as live Markdown or HTML; padded where it starts or ends with a backtick.
std::string code(const std::string& s) {
  size_t longest = 0, run = 0;
  for (char c : s) run = c == '`' ? run + 1 : 0, longest = std::max(longest, run);
  const std::string fence(longest + 1, '`');
  const bool pad = !s.empty() && (s.front() == '`' || s.back() == '`');
  return fence + (pad ? " " : "") + s + (pad ? " " : "") + fence;
}

// Markdown table cells: a pipe would end the cell, a newline the row.
std::string cell(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '|')
      o += "\\|";
    else if (c == '\n' || c == '\r')
      o += ' ';
    else
      o += c;
  }
  return o.empty() ? "" : code(o);
}

std::string summary_of(const EditDiff& e) {
  if (e.status == EditStatus::kReordered) return "moved in the application order";
  std::string s;
  for (const KeyChange& c : e.changes) {
    if (s.size() > 60) return s + ", ...";
    s += (s.empty() ? "" : ", ") + c.key;
  }
  for (const FileChange& f : e.files) s += (s.empty() ? "" : ", ") + f.key + " (file)";
  // (An added or removed edit's point lists are among its keys already.)
  if (e.status == EditStatus::kChanged)
    for (const FootprintChange& f : e.footprints)
      if (s.find(f.key) == std::string::npos) s += (s.empty() ? "" : ", ") + f.key + " (geometry)";
  return s;
}

// A file path as a Markdown link target: an id may hold '#', '%', ')' or a space, which a link
// reads as a fragment, an escape, its end or its title (the pictures of "lot#12" were not found).
std::string url_path(const std::string& path) {
  static const char* kHex = "0123456789ABCDEF";
  std::string out;
  for (const char c : path) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (std::isalnum(u) || c == '/' || c == '.' || c == '-' || c == '_' || c == '~')
      out += c;
    else
      out += {'%', kHex[u >> 4], kHex[u & 15]};
  }
  return out;
}

void markdown_edit(std::string& s, const EditDiff& e, const ReportOptions& o) {
  s += "\n### " + std::string(sign(e.status)) + " `" + e.id + "` (" + e.kind + ", " +
       status_name(e.status) + ")\n\n";
  if (!e.changes.empty()) {
    s += "| key | old | new |\n|---|---|---|\n";
    for (const KeyChange& c : e.changes)
      s += "| " + c.key + " | " + cell(c.old_value) + " | " + cell(c.new_value) + " |\n";
    s += "\n";
  }
  for (const FootprintChange& f : e.footprints) s += "- " + f.key + ": " + footprint_text(f) + "\n";
  for (const FileChange& f : e.files) s += "- " + f.key + ": " + code(file_text(f)) + "\n";
  if (const EditEffect* f = effect_of(o, e)) {
    s += "- ground: " + ground_text(f->ground) + "\n";
    for (const LevelEffect& l : f->levels) s += "- " + level_text(l) + "\n";
    if (!f->parameters.empty()) {
      s += "\n| resolved | old | new |\n|---|---|---|\n";
      for (const ParamChange& p : f->parameters)
        s += "| " + p.key + " | " + cell(p.old_value) + " | " + cell(p.new_value) + " |\n";
    }
  }
  if (!o.images.empty() && has_pictures(e)) {
    const std::string b = url_path(o.images + "/" + e.id);
    s += "\n| before | after | dz |\n|---|---|---|\n| ![before](" + b + "-before.png) | ![after](" +
         b + "-after.png) | ![dz](" + b + "-dz.png) |\n";
  }
}

}  // namespace

std::string diff_markdown(const ManifestDiff& d, const ReportOptions& o) {
  std::string s = "## r3dm-edit diff " + code(d.old_label) + " → " + code(d.new_label) + "\n\n";
  s += "**" + diff_total(d) + "**\n";
  if (!d.manifest_changes.empty()) {
    s += "\nManifest:\n\n| key | old | new |\n|---|---|---|\n";
    for (const KeyChange& c : d.manifest_changes)
      s += "| " + c.key + " | " + cell(c.old_value) + " | " + cell(c.new_value) + " |\n";
  }
  s += o.effects ? "\n| | edit | kind | status | what | files | cut / fill m³ | max \\|dz\\| m |\n"
                   "|---|---|---|---|---|---|---|---|\n"
                 : "\n| | edit | kind | status | what |\n|---|---|---|---|---|\n";
  for (const EditDiff& e : d.edits) {
    if (e.status == EditStatus::kUnchanged) continue;
    s += std::string("| ") + sign(e.status) + " | `" + e.id + "` | " + e.kind + " | " +
         status_name(e.status) + " | " + summary_of(e) + " |";
    if (o.effects) {
      const EditEffect* f = effect_of(o, e);
      s += f ? " " + std::to_string(f->files_new) + " | " + fixed(f->ground.cut, 1) + " / " +
                   fixed(f->ground.fill, 1) + " | " + fixed(f->ground.max_abs_dz, 2) + " |"
             : " | | |";
    }
    s += "\n";
  }
  // (A reordered edit has a section only for its effect: it has no key changes to list.)
  for (const EditDiff& e : d.edits)
    if (e.status != EditStatus::kUnchanged &&
        (e.status != EditStatus::kReordered || effect_of(o, e)))
      markdown_edit(s, e, o);
  return s;
}

}  // namespace r3dm
