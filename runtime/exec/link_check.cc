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

// Whether `link` (from the file of tile `file`) is the layout's link to a child tile of `file`.
bool is_child_link(const DatasetInfo& info, const TileKey& file, const std::string& link) {
  auto k = TileKey::parse(fs::path(link).stem().string());
  return k && k->level == file.level + 1 && k->parent() == file &&
         fs::path(link).lexically_normal() == fs::path(layout_link(info, file, *k));
}

struct LinkVisitor : osg::NodeVisitor {
  LinkVisitor(const DatasetInfo& i, const TileKey& f)
      : osg::NodeVisitor(TRAVERSE_ALL_CHILDREN), info(i), file(f) {}
  void look(const std::string& name, const char* what) {
    if (bad.empty() && !name.empty() && !is_child_link(info, file, name))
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
                             " is not a child tile's file at the dataset layout's path (a copy "
                             "would page a viewer elsewhere, maybe outside the dataset)");
}

Status check_descriptor_links(const TileDescriptor& d, const DatasetInfo& info, const TileKey& file,
                              const std::string& where) {
  const std::string own = fs::path(info.file_path(file)).filename().string();
  if (!d.model_link.empty() && d.model_link != own)
    return Status::input_error(where + ": <model link=\"" + d.model_link +
                               "\"> is not the tile's file " + own);
  for (const DescriptorLevel& c : d.children) {
    auto k = TileKey::parse(c.name);
    if (!k || c.link.empty()) continue;  // (names are checked by the caller)
    if (fs::path(c.link).lexically_normal() != fs::path(layout_link(info, file, *k)))
      return Status::input_error(where + ": <link>" + c.link + "</link> of " + c.name +
                                 " is not its file at the dataset layout's path " +
                                 layout_link(info, file, *k));
  }
  return {};
}

}  // namespace r3dm::exec
