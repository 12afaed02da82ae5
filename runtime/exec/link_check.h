#pragma once
// The links of a source file the build rewrites: where a viewer pages to (PagedLOD and
// ProxyNode file names, resolved against the file's own folder) and what its descriptor names
// (<model link>, each child level's <link>). Each must be the dataset layout's own path for
// that tile: a rewritten file is a new file, and a link copied into it from a hostile or
// corrupt source could send a viewer outside the output (../../etc/x.osgb, an absolute path).
#include <osg/Node>
#include <string>

#include "runtime/dataset.h"
#include "runtime/result.h"

namespace r3dm::exec {

// The link from the file of tile `file` (a file key) to the file holding tile `child`, as the
// layout writes it: relative to the first file's folder.
std::string layout_link(const DatasetInfo& info, const TileKey& file, const TileKey& child);

// Every non-empty PagedLOD or ProxyNode file name below `root` (the file of tile `file`, at
// `where` for messages) named like a tile is layout_link of a child tile of `file`, and any other
// is a relative path that stays inside the dataset; else an input error naming the link.
Status check_node_links(osg::Node& root, const DatasetInfo& info, const TileKey& file,
                        const std::string& where);

// What is wrong with the descriptor's links, or "": its <model link> must be the file's own
// name and every child level's <link> layout_link of that child (an empty one is left as it is).
std::string descriptor_link_problem(const TileDescriptor& d, const DatasetInfo& info,
                                    const TileKey& file);

}  // namespace r3dm::exec
