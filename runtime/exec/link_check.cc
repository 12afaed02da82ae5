#include "runtime/exec/link_check.h"

#include <filesystem>
#include <osg/NodeVisitor>
#include <osg/PagedLOD>
#include <osg/ProxyNode>

namespace r3dm::exec {

namespace fs = std::filesystem;

std::string layout_link(const DatasetInfo& info, const TileKey& file, const TileKey& child) {
  const fs::path from = fs::path(info.file_path(file)).parent_path();
  return fs::path(info.file_path(info.file_key(child))).lexically_relative(from).generic_string();
}

namespace {

// Whether `link` (from the file of tile `file`) may be copied: a link named like a tile must be
// the layout's link to a child tile of `file`; any other (a per-object LOD file of the source)
// must stay inside the dataset, resolved against the file's own folder.
bool allowed_link(const DatasetInfo& info, const TileKey& file, const std::string& link) {
  const fs::path l(link);
  if (l.is_absolute() || link.find('\\') != std::string::npos) return false;
  if (auto k = TileKey::parse(l.stem().string()))
    return k->level == file.level + 1 && k->parent() == file &&
           l.lexically_normal() == fs::path(layout_link(info, file, *k));
  const fs::path joined = (fs::path(info.file_path(file)).parent_path() / l).lexically_normal();
  return !joined.empty() && *joined.begin() != "..";
}

struct LinkVisitor : osg::NodeVisitor {
  LinkVisitor(const DatasetInfo& i, const TileKey& f)
      : osg::NodeVisitor(TRAVERSE_ALL_CHILDREN), info(i), file(f) {}
  void look(const std::string& name, const char* what) {
    if (bad.empty() && !name.empty() && !allowed_link(info, file, name))
      bad = std::string(what) + " link '" + name + "'";
  }
  void apply(osg::PagedLOD& p) override {
    for (unsigned i = 0; i < p.getNumFileNames(); ++i) look(p.getFileName(i), "PagedLOD");
    traverse(p);
  }
  void apply(osg::ProxyNode& p) override {
    for (unsigned i = 0; i < p.getNumFileNames(); ++i) look(p.getFileName(i), "ProxyNode");
    traverse(p);
  }
  const DatasetInfo& info;
  const TileKey& file;
  std::string bad;
};

}  // namespace

Status check_node_links(osg::Node& root, const DatasetInfo& info, const TileKey& file,
                        const std::string& where) {
  LinkVisitor v(info, file);
  root.accept(v);
  if (v.bad.empty()) return {};
  return Status::input_error(where + ": " + v.bad +
                             " is neither a child tile's file at the dataset layout's path nor "
                             "a file inside the dataset (a copy would page a viewer elsewhere)");
}

std::string descriptor_link_problem(const TileDescriptor& d, const DatasetInfo& info,
                                    const TileKey& file) {
  const std::string own = fs::path(info.file_path(file)).filename().string();
  if (!d.model_link.empty() && fs::path(d.model_link).lexically_normal() != fs::path(own))
    return "<model link=\"" + d.model_link + "\"> is not the tile's file " + own;
  for (const DescriptorLevel& c : d.children) {
    auto k = TileKey::parse(c.name);
    if (!k || c.link.empty()) continue;  // (names are checked by the caller)
    const std::string want = layout_link(info, file, *k);
    if (fs::path(c.link).lexically_normal() != fs::path(want))
      return "<link>" + c.link + "</link> of " + c.name +
             " is not its file at the dataset layout's path " + want;
  }
  return "";
}

}  // namespace r3dm::exec
