#pragma once
// snapshot: a top-down picture of one level of a dataset (every drawable of its transforms
// rasterized, terrain and inserted models, and hillshaded), for reviewing edits as before/after
// images; georeferenced by a world file and a .prj (runtime/picture.h).
#include <array>
#include <filesystem>
#include <optional>
#include <osg/Node>
#include <vector>

#include "runtime/result.h"

namespace r3dm {

struct SnapshotOptions {
  int level = -1;                          // -1: the finest level
  std::array<double, 4> bbox{0, 0, 0, 0};  // xmin ymin xmax ymax; all zero: the whole extent
  double pixel = 0.5;                      // metres per pixel
  double z_exaggeration = 2.0;             // for the hillshade
  // Colour range in metres; unset: the dataset's extent. Give the same range to the before and
  // after pictures of a change, so that an untouched pixel keeps its colour.
  std::optional<std::array<double, 2>> zrange;
};

// Writes the picture (PNG or JPEG by the extension of `out`, anything else an input error) with
// its world file and .prj beside it. Refused inside a dataset folder.
Status snapshot(const std::filesystem::path& dataset, const SnapshotOptions& o,
                const std::filesystem::path& out);

// The triangles of every Geometry below `node` in the coordinates of `node`'s parent (its own
// and nested transforms applied), appended as xyz triplets and indices.
void collect_triangles(osg::Node& node, std::vector<double>& xyz, std::vector<uint32_t>& tri);

}  // namespace r3dm
