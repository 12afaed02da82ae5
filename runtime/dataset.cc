#include "runtime/dataset.h"

#include <tinyxml2.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>
#include <string_view>

#include "runtime/bounded_read.h"
#include "runtime/crs_check.h"
#include "runtime/fsutil.h"
#include "runtime/safe_write.h"

namespace r3dm {

namespace fs = std::filesystem;
using tinyxml2::XMLDocument;
using tinyxml2::XMLElement;

void append_fixed(std::string& out, double v, int decimals) {
  if (v == 0.0) v = 0.0;  // no "-0.000000"
  // std::to_chars: the exact decimal value rounded, as printf's "%.*f" writes it, without the
  // locale and several times faster (a lock file formats every edit's coordinates).
  char buf[512];
  auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
  std::string_view s;
  std::string big;
  if (r.ec == std::errc()) {
    s = std::string_view(buf, size_t(r.ptr - buf));
  } else {  // more than 512 characters: a huge value or precision
    big.resize(size_t(std::snprintf(nullptr, 0, "%.*f", decimals, v)) + 1);
    big.resize(size_t(std::snprintf(big.data(), big.size(), "%.*f", decimals, v)));
    s = big;
  }
  if (s.find_first_not_of("-0.") == std::string::npos && !s.empty() && s[0] == '-')
    s.remove_prefix(1);
  out.append(s);
}

std::string format_fixed(double v, int decimals) {
  std::string s;
  append_fixed(s, v, decimals);
  return s;
}

std::string DatasetInfo::file_path(const TileKey& k) const {
  return std::to_string(k.level) + "/" + std::to_string(k.x) + "/" + k.name() + "." + format;
}

std::string DatasetInfo::descriptor_path(const TileKey& k) const {
  return std::to_string(k.level) + "/" + std::to_string(k.x) + "/" + k.name() + ".xml";
}

namespace {

template <size_t N>
std::string join(const std::array<double, N>& v) {
  std::string s;
  for (size_t i = 0; i < N; ++i) s += (i ? " " : "") + format_fixed(v[i]);
  return s;
}

std::string join_bbox(const Box3& b) {
  return join(std::array<double, 6>{b.min[0], b.max[0], b.min[1], b.max[1], b.min[2], b.max[2]});
}

XMLElement* add(XMLElement* parent, const char* name, const std::string& text) {
  XMLElement* e = parent->InsertNewChildElement(name);
  e->SetText(text.c_str());
  return e;
}

Status save(XMLDocument& doc, const fs::path& file) {
  tinyxml2::XMLPrinter printer;
  doc.Print(&printer);
  return write_file_atomic(file, std::string_view(printer.CStr(), size_t(printer.CStrSize() - 1)));
}

// Reads whitespace-separated numbers; fails unless exactly `n` finite values are present.
bool numbers(const XMLElement* e, double* out, int n) {
  if (!e || !e->GetText()) return false;
  std::istringstream in(e->GetText());
  in.imbue(std::locale::classic());
  for (int i = 0; i < n; ++i)
    if (!(in >> out[i]) || !std::isfinite(out[i])) return false;
  std::string rest;
  return !(in >> rest);
}

struct Reader {
  fs::path file;
  std::string error;
  const XMLElement* need(const XMLElement* parent, const char* name) {
    const XMLElement* e = parent ? parent->FirstChildElement(name) : nullptr;
    if (!e && error.empty())
      error = file.string() + ":" + std::to_string(parent ? parent->GetLineNum() : 0) +
              ": missing <" + name + ">";
    return e;
  }
  std::string text(const XMLElement* parent, const char* name) {
    const XMLElement* e = need(parent, name);
    return e && e->GetText() ? e->GetText() : "";
  }
  void nums(const XMLElement* parent, const char* name, double* out, int n) {
    const XMLElement* e = need(parent, name);
    if (e && !numbers(e, out, n) && error.empty())
      error = file.string() + ":" + std::to_string(e->GetLineNum()) + ": <" + name + "> needs " +
              std::to_string(n) + " finite numbers";
  }
  void box(const XMLElement* parent, Box3& b, const char* name = "bbox") {
    double v[6] = {0, 0, 0, 0, 0, 0};
    nums(parent, name, v, 6);
    b.min = {v[0], v[2], v[4]};
    b.max = {v[1], v[3], v[5]};
  }
  bool integer(const XMLElement* parent, const char* name, int64_t& out) {
    const XMLElement* e = need(parent, name);
    if (!e) return false;
    if (e->QueryInt64Text(&out) != tinyxml2::XML_SUCCESS) {
      if (error.empty())
        error = file.string() + ":" + std::to_string(e->GetLineNum()) + ": <" + name +
                "> must be an integer";
      return false;
    }
    return true;
  }
};

Result<const XMLElement*> load(XMLDocument& doc, const fs::path& file, const char* root) {
  auto text =
      read_file_bounded(file, uint64_t(64) << 20);  // (a FIFO or device would block tinyxml2)
  if (!text.ok()) return text.status();
  if (doc.Parse(text->data(), text->size()) != tinyxml2::XML_SUCCESS)
    return Status::input_error(file.string() + ": not valid XML (" +
                               (doc.ErrorStr() ? doc.ErrorStr() : "unreadable") + ")");
  const XMLElement* r = doc.RootElement();
  if (!r || std::string(r->Name()) != root)
    return Status::input_error(file.string() + ": root element must be <" + root + ">");
  return r;
}

}  // namespace

Status write_dataset_info(const fs::path& file, const DatasetInfo& info) {
  XMLDocument doc;
  doc.InsertEndChild(doc.NewDeclaration());
  XMLElement* r = doc.NewElement("r3dm_dataset");
  doc.InsertEndChild(r);
  r->SetAttribute("version", "1");
  add(r, "software", info.software);
  XMLElement* cs = r->InsertNewChildElement("cs");
  add(cs, "hcs", info.hcs);
  add(cs, "vcs", info.vcs);
  XMLElement* g = r->InsertNewChildElement("grid");
  add(g, "origin", join(std::array<double, 2>{info.grid.origin_x, info.grid.origin_y}));
  add(g, "leaf_level", std::to_string(info.grid.leaf_level));
  add(g, "leaf_size", format_fixed(info.grid.leaf_size));
  add(g, "root_level", std::to_string(info.root_level));
  add(r, "format", info.format);
  add(r, "extent", join_bbox(info.extent));
  XMLElement* s = r->InsertNewChildElement("synth");
  add(s, "grid_cells", std::to_string(info.grid_cells));
  add(s, "texture_size", std::to_string(info.texture_size));
  add(s, "tin_error", format_fixed(info.tin_error));
  XMLElement* roots = r->InsertNewChildElement("roots");
  for (const TileKey& k : info.roots) add(roots, "tile", k.name());
  return save(doc, file);
}

Result<DatasetInfo> read_dataset_info(const fs::path& file) {
  // A dataset.xml that is a symbolic link out of its folder would describe another dataset.
  std::error_code ec;
  if (fs::is_symlink(file, ec)) {
    const fs::path real = fs::canonical(file, ec), folder = fs::canonical(file.parent_path(), ec);
    if (!ec && !path_within(real, folder))
      return Status::input_error(file.string() + ": a symbolic link to " + real.string() +
                                 ", outside the dataset");
  }
  XMLDocument doc;
  auto root = load(doc, file, "r3dm_dataset");
  if (!root.ok()) return root.status();
  const XMLElement* r = *root;
  Reader rd{file, {}};
  DatasetInfo info;
  info.software = rd.text(r, "software");
  const XMLElement* cs = rd.need(r, "cs");
  info.hcs = rd.text(cs, "hcs");
  if (cs && cs->FirstChildElement("vcs") && cs->FirstChildElement("vcs")->GetText())
    info.vcs = cs->FirstChildElement("vcs")->GetText();
  const XMLElement* g = rd.need(r, "grid");
  double origin[2] = {0, 0};
  rd.nums(g, "origin", origin, 2);
  info.grid.origin_x = origin[0];
  info.grid.origin_y = origin[1];
  int64_t leaf = 0, root_level = 0;
  rd.integer(g, "leaf_level", leaf);
  rd.nums(g, "leaf_size", &info.grid.leaf_size, 1);
  rd.integer(g, "root_level", root_level);
  info.grid.leaf_level = int(leaf);
  info.root_level = int(root_level);
  info.format = rd.text(r, "format");
  rd.box(r, info.extent, "extent");
  if (const XMLElement* s = r->FirstChildElement("synth")) {
    int64_t v = 0;
    if (s->FirstChildElement("grid_cells") && rd.integer(s, "grid_cells", v))
      info.grid_cells = int(std::clamp<int64_t>(v, -1, int64_t(1) << 30));
    if (s->FirstChildElement("texture_size") && rd.integer(s, "texture_size", v))
      info.texture_size = int(v);
    if (s->FirstChildElement("tin_error")) rd.nums(s, "tin_error", &info.tin_error, 1);
    // The build takes each level's sample spacing and error bound from these two: a value out of
    // range would make it sample an outline billions of times or never.
    if (rd.error.empty() && (info.grid_cells < 1 || info.grid_cells > 65536 ||
                             !(info.tin_error >= 0 && info.tin_error <= 100)))
      rd.error = file.string() + ":" + std::to_string(s->GetLineNum()) +
                 ": <synth> needs grid_cells in 1..65536 and tin_error in 0..100";
  }
  if (const XMLElement* roots = rd.need(r, "roots"); roots) {
    std::set<TileKey> seen;
    for (const XMLElement* t = roots->FirstChildElement("tile"); t;
         t = t->NextSiblingElement("tile")) {
      auto k = TileKey::parse(t->GetText() ? t->GetText() : "");
      if (!k || k->level != info.root_level) {
        if (rd.error.empty())
          rd.error = file.string() + ":" + std::to_string(t->GetLineNum()) +
                     ": root tile must be map_<root_level>_X_Y";
        break;
      }
      // Listed twice, a root would be counted, checked and published twice.
      if (rd.error.empty() && !seen.insert(*k).second)
        rd.error = file.string() + ":" + std::to_string(t->GetLineNum()) + ": root tile " +
                   k->name() + " is listed twice in <roots>";
      info.roots.push_back(*k);
    }
  }
  if (rd.error.empty()) {
    if (info.format != "osgb" && info.format != "ive")
      rd.error = file.string() + ": <format> must be osgb or ive, not '" + info.format + "'";
    else if (info.grid.leaf_level < 1 || info.grid.leaf_level > 30 || info.root_level < 0 ||
             info.root_level >= info.grid.leaf_level)
      rd.error = file.string() + ": need 0 <= root_level < leaf_level <= 30";
    else if (!(info.grid.leaf_size > 0))
      rd.error = file.string() + ": <leaf_size> must be positive";
    else if (info.hcs.empty())
      rd.error = file.string() + ": <hcs> is empty";
    // PROJ and GDAL would open a grid or file the dataset's CRS names (a FIFO blocks).
    for (const char* part : {"hcs", "vcs"}) {
      const std::string& text = part[0] == 'h' ? info.hcs : info.vcs;
      if (std::string why = crs_text_problem(text); rd.error.empty() && !why.empty())
        rd.error = file.string() + ":" + std::to_string(cs->FirstChildElement(part)->GetLineNum()) +
                   ": <" + part + "> is not accepted: " + why;
    }
  }
  if (!rd.error.empty()) return Status::input_error(rd.error);
  return info;
}

Status write_descriptor(const fs::path& file, const TileDescriptor& d) {
  XMLDocument doc;
  doc.InsertEndChild(doc.NewDeclaration());
  XMLElement* s3d = doc.NewElement("s3d");
  doc.InsertEndChild(s3d);
  s3d->SetAttribute("version", "0.91");
  XMLElement* m = s3d->InsertNewChildElement("model");
  m->SetAttribute("link", d.model_link.c_str());
  XMLElement* meta = m->InsertNewChildElement("meta");
  add(meta, "version", d.version);
  add(meta, "date", d.date);
  XMLElement* cs = meta->InsertNewChildElement("cs");
  add(cs, "hcs", d.hcs);
  add(cs, "vcs", d.vcs);
  add(m, "name", d.name);
  add(m, "translate", join(d.translate));
  add(m, "rotate", join(d.rotate));
  add(m, "bbox", join_bbox(d.bbox));
  add(m, "resolution", format_fixed(d.resolution));
  XMLElement* lod = m->InsertNewChildElement("lod");
  for (const DescriptorLevel& c : d.children) {
    XMLElement* l = lod->InsertNewChildElement("level");
    add(l, "name", c.name);
    add(l, "translate", join(c.translate));
    add(l, "rotate", join(c.rotate));
    add(l, "bbox", join_bbox(c.bbox));
    add(l, "resolution", format_fixed(c.resolution));
    add(l, "link", c.link);
  }
  return save(doc, file);
}

Result<TileDescriptor> read_descriptor(const fs::path& file) {
  XMLDocument doc;
  auto root = load(doc, file, "s3d");
  if (!root.ok()) return root.status();
  Reader rd{file, {}};
  const XMLElement* m = rd.need(*root, "model");
  TileDescriptor d;
  if (m) {
    d.model_link = m->Attribute("link") ? m->Attribute("link") : "";
    const XMLElement* meta = rd.need(m, "meta");
    d.version = rd.text(meta, "version");
    d.date = rd.text(meta, "date");
    const XMLElement* cs = rd.need(meta, "cs");
    d.hcs = rd.text(cs, "hcs");
    if (cs && cs->FirstChildElement("vcs") && cs->FirstChildElement("vcs")->GetText())
      d.vcs = cs->FirstChildElement("vcs")->GetText();
    d.name = rd.text(m, "name");
    rd.nums(m, "translate", d.translate.data(), 3);
    rd.nums(m, "rotate", d.rotate.data(), 3);
    rd.box(m, d.bbox);
    rd.nums(m, "resolution", &d.resolution, 1);
    if (const XMLElement* lod = rd.need(m, "lod")) {
      for (const XMLElement* l = lod->FirstChildElement("level"); l;
           l = l->NextSiblingElement("level")) {
        DescriptorLevel c;
        c.name = rd.text(l, "name");
        rd.nums(l, "translate", c.translate.data(), 3);
        rd.nums(l, "rotate", c.rotate.data(), 3);
        rd.box(l, c.bbox);
        rd.nums(l, "resolution", &c.resolution, 1);
        c.link = rd.text(l, "link");
        d.children.push_back(std::move(c));
      }
    }
  }
  if (!rd.error.empty()) return Status::input_error(rd.error);
  return d;
}

Result<Dataset> Dataset::open(const fs::path& root) {
  std::error_code ec;
  if (!fs::is_directory(root, ec))
    return Status::error(root.string() + ": not a directory (expected an R3DM dataset folder)");
  if (!fs::exists(root / "dataset.xml", ec)) {
    // A folder inside a dataset (a level, a column), or one holding a dataset: name the dataset.
    std::string guess;
    for (fs::path p = fs::absolute(root, ec).lexically_normal();
         guess.empty() && p.has_relative_path(); p = p.parent_path())
      if (fs::exists(p / "dataset.xml", ec)) guess = p.string();
    for (fs::directory_iterator it(root, ec), end; guess.empty() && !ec && it != end;
         it.increment(ec))
      if (fs::exists(it->path() / "dataset.xml", ec)) guess = it->path().string();
    return Status::error(root.string() + ": not an R3DM dataset (no dataset.xml)" +
                         (guess.empty() ? std::string() : " \u2014 did you mean " + guess + "?"));
  }
  auto info = read_dataset_info(root / "dataset.xml");
  if (!info.ok()) return info.status();
  // A listed root that is not there is a broken dataset, not ground outside it
  // (docs/building.md): builds would publish the bad list again.
  for (const TileKey& k : info->roots)
    if (!fs::is_regular_file(root / info->file_path(k), ec))
      return Status::input_error((root / "dataset.xml").string() + ": root tile " + k.name() +
                                 " is listed in <roots> but " + info->file_path(k) +
                                 " does not exist");
  return Dataset{root, std::move(*info)};
}

}  // namespace r3dm
