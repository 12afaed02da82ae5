#pragma once
// root.osgb: one file a viewer can open for the whole dataset (docs/dataset-format.md).
#include <array>
#include <filesystem>
#include <map>

#include "runtime/dataset.h"
#include "runtime/result.h"

namespace r3dm {

inline constexpr const char* kRootFileName = "root.osgb";

// Writes `dataset_dir`/root.osgb: an osg::Group named "root" holding one osg::PagedLOD per root
// tile of `info` (in info.roots order), each loading that tile's file, named relative to the
// dataset folder ("L/X/map_L_X_Y.ext") over the range [0, FLT_MAX), with the tile's bounding
// sphere (its square, z from info.extent) as centre and radius. No database path is stored:
// osgDB takes root.osgb's folder when it reads it, so the dataset can be moved. An existing
// root.osgb is unlinked first, never written through (it may be a hard link into another dataset).
// `subtrees`: the world extent (xmin ymin zmin xmax ymax zmax) of what a root tile's subtree
// draws, where a build knows it (an inserted model reaches past the squares): the sphere's radius
// grows to hold it, since a viewer culls the whole subtree by that sphere.
using SubtreeExtents = std::map<TileKey, std::array<double, 6>>;
Status write_root_file(const std::filesystem::path& dataset_dir, const DatasetInfo& info,
                       const SubtreeExtents& subtrees = {});

}  // namespace r3dm
