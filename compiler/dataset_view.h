#pragma once
// The dataset as resolve and select see it: tile existence confirmed by descriptors and the
// finest-level surface, each file read lazily, once, and only when asked for.
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <osg/Node>
#include <osg/ref_ptr>
#include <string>
#include <vector>

#include "runtime/dataset.h"
#include "runtime/kernels/tin_locator.h"

namespace r3dm {

class DatasetView {
 public:
  explicit DatasetView(const Dataset& ds);
  ~DatasetView();

  // Whether tile k exists: its file's descriptor names it (a finest tile: its parent's lists it).
  bool exists(const TileKey& k);
  // The finest-level surface at a dataset position; nullopt where no finest tile holds it.
  std::optional<double> terrain(double x, double y);
  // Files that should exist (dataset.xml or a parent descriptor names them) but are missing,
  // unreadable or corrupt, one message each naming the file; resolve fails on any of them.
  const std::vector<std::string>& errors() const { return errors_; }

 private:
  struct Leaf;
  bool file_exists(const TileKey& file_key);
  Result<std::filesystem::path> inside(const std::filesystem::path& p);
  const TileDescriptor* descriptor(const TileKey& file_key);
  const Leaf* leaf_mesh(const TileKey& k);

  const Dataset& ds_;
  std::vector<TileKey> roots_;  // dataset.xml's roots, sorted (the file may list them any way)
  std::map<TileKey, std::optional<TileDescriptor>> descriptors_;
  std::map<TileKey, osg::ref_ptr<osg::Node>> files_;
  std::map<TileKey, std::unique_ptr<Leaf>> leaves_;
  std::map<TileKey, bool> file_exists_;
  std::vector<std::string> errors_;
  std::filesystem::path root_;  // the dataset's real path
};

}  // namespace r3dm
