#pragma once
// The pictures of one changed edit (`diff --images`): <id>-before.png, <id>-after.png and
// <id>-dz.png, with world files and .prj, over the edit's influence box (both versions) and a
// margin, drawn from the in-memory preview of the finest level (runtime/exec/preview.h).
#include <array>
#include <filesystem>
#include <string>

#include "runtime/exec/preview.h"

namespace r3dm {

struct EditPictures {
  std::string before, after, dz;  // file names written, inside the folder
  double dz_range = 0;            // metres at the ends of the dz ramp
};

// The margin around an edit's box that its pictures show, in metres.
constexpr double kPictureMargin = 16.0;

// Draws the edit `id` into `dir` (made if missing; refused inside a dataset). Before and after use
// the colour range `zrange` (give every picture of a review the same). Models are drawn.
Result<EditPictures> write_edit_pictures(const exec::Preview& preview, const Plan& old_plan,
                                         const Plan& new_plan, const std::string& id,
                                         const std::filesystem::path& dir,
                                         const std::array<double, 2>& zrange);

}  // namespace r3dm
