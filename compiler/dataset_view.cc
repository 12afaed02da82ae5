#include "compiler/dataset_view.h"

#include <algorithm>
#include <filesystem>

#include "runtime/fsutil.h"
#include "runtime/tile_io.h"

namespace r3dm {

namespace fs = std::filesystem;

struct DatasetView::Leaf {
  std::vector<double> xyz;
  std::vector<uint32_t> idx;
  std::unique_ptr<TinLocator> locator;
};

DatasetView::DatasetView(const Dataset& ds) : ds_(ds), roots_(ds.info.roots) {
  std::sort(roots_.begin(), roots_.end());
}
DatasetView::~DatasetView() = default;

// Existence follows the links a viewer follows: dataset.xml lists the root files, each file's
// descriptor lists its children. Whatever is listed must then be readable.
bool DatasetView::file_exists(const TileKey& f) {
  if (auto it = file_exists_.find(f); it != file_exists_.end()) return it->second;
  bool yes = false;
  if (f.level <= ds_.info.root_level) {
    yes = std::binary_search(roots_.begin(), roots_.end(), f);
  } else if (file_exists(f.parent())) {
    if (const TileDescriptor* d = descriptor(f.parent()))
      for (const DescriptorLevel& l : d->children) yes = yes || l.name == f.name();
  }
  return file_exists_[f] = yes;
}

bool DatasetView::exists(const TileKey& k) {
  const TileKey f = ds_.info.file_key(k);
  if (!file_exists(f)) return false;
  const TileDescriptor* d = descriptor(f);
  if (!d) return false;
  if (k.level != ds_.info.grid.leaf_level) return true;
  for (const DescriptorLevel& l : d->children)
    if (l.name == k.name()) return true;
  return false;
}

std::optional<double> DatasetView::terrain(double x, double y) {
  const Leaf* leaf = leaf_mesh(ds_.info.grid.key_at(ds_.info.grid.leaf_level, x, y));
  if (!leaf) return std::nullopt;
  return leaf->locator->height(x, y);
}

// A file of the dataset by path; a symbolic link out of the dataset is an error (plan reads
// exactly what build would, and build refuses those).
Result<fs::path> DatasetView::inside(const fs::path& p) {
  std::error_code ec;
  if (root_.empty()) root_ = fs::canonical(ds_.root, ec);
  const fs::path real = fs::weakly_canonical(p, ec);
  if (!root_.empty() && !path_within(real, root_))
    return Status::input_error(p.string() + ": a symbolic link to " + real.string() +
                               ", outside the dataset");
  return real;
}

const TileDescriptor* DatasetView::descriptor(const TileKey& f) {
  auto it = descriptors_.find(f);
  if (it == descriptors_.end()) {
    std::optional<TileDescriptor> d;
    auto path = inside(ds_.descriptor(f));
    auto r = path.ok() ? read_descriptor(*path) : Result<TileDescriptor>(path.status());
    if (r.ok())
      d = std::move(*r);
    else
      errors_.push_back(r.status().message() + " (the descriptor of tile file " +
                        ds_.info.file_path(f) + ", listed by the dataset)");
    it = descriptors_.emplace(f, std::move(d)).first;
  }
  return it->second ? &*it->second : nullptr;
}

const DatasetView::Leaf* DatasetView::leaf_mesh(const TileKey& k) {
  auto it = leaves_.find(k);
  if (it != leaves_.end()) return it->second.get();
  std::unique_ptr<Leaf> leaf;
  if (exists(k)) {
    const TileKey f = ds_.info.file_key(k);
    auto fit = files_.find(f);
    if (fit == files_.end()) {
      auto path = inside(ds_.file(f));
      auto n = path.ok() ? read_node(*path) : Result<osg::ref_ptr<osg::Node>>(path.status());
      if (!n.ok()) errors_.push_back(n.status().message());
      fit = files_.emplace(f, n.ok() ? *n : osg::ref_ptr<osg::Node>()).first;
    }
    if (fit->second) {
      auto ts = find_transforms(fit->second.get());
      auto t = ts.find(k.name());
      auto m = t != ts.end() ? read_tile_mesh(*t->second)
                             : Result<TileMesh>(Status::error("no transform " + k.name()));
      if (!m.ok()) errors_.push_back(ds_.info.file_path(f) + ": " + m.status().message());
      if (m.ok()) {
        leaf = std::make_unique<Leaf>();
        for (size_t v = 0; v < m->vertex_count(); ++v)
          for (int c = 0; c < 3; ++c)
            leaf->xyz.push_back(m->anchor[size_t(c)] + double(m->xyz[3 * v + size_t(c)]));
        leaf->idx = m->indices;
        leaf->locator = std::make_unique<TinLocator>(leaf->xyz, leaf->idx);
      }
    }
  }
  return leaves_.emplace(k, std::move(leaf)).first->second.get();
}

}  // namespace r3dm
