#pragma once
// A dataset as a viewer sees it: paged through OSG's own DatabasePager, the way osgviewer pages
// it, from the root files to the finest level. A child is found as its PagedLOD's DatabasePath +
// file name, exactly as osg::PagedLOD asks the pager; every file osgDB is asked to open is seen
// by a ReadFileCallback. So a link that reaches outside the dataset (the source it was built
// from, say) or depends on the working folder is caught, not only a missing file.
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "runtime/result.h"

namespace r3dm {

struct PagerReport {
  size_t files_paged = 0;                   // files loaded: root.osgb and every tile file
  std::set<std::string> transforms;         // names of every MatrixTransform in the paged scene
  std::vector<std::string> opened_outside;  // files osgDB opened outside the dataset folder
  std::vector<std::string> problems;        // links that fail to load, leave or depend on the cwd
  bool ok() const { return opened_outside.empty() && problems.empty(); }
};

// Pages the dataset from root.osgb (or, without one, every root file of dataset.xml) to the
// finest level. Opens the roots by their absolute
// real path, so every link that is written correctly (relative to its file) resolves to an
// absolute path inside the dataset whatever the working folder; a relative request is a link
// that would depend on the viewer's working folder. Not thread-safe with other osgDB reads in
// the process (the ReadFileCallback is the Registry's, for the duration).
Result<PagerReport> page_like_a_viewer(const std::filesystem::path& dataset);

}  // namespace r3dm
