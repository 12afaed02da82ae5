#pragma once
// Helpers of the sculpt tests: a scripted "modelling tool", and how far each coarse level of a
// patched build is from the finest change it should follow.
#include <array>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

namespace r3dm::test {

// The modelling tool: lowers everything within `radius` of (cx, cy) (file coordinates) by up
// to `depth` with a smooth bowl, optionally also moving `border_x` vertices, then saves.
void sculpt(const std::filesystem::path& in, const std::filesystem::path& out, double cx, double cy,
            double radius, double depth, double border_x = NAN);

// One coarse level of `out` (a build of a patch on the dataset `src`) every quarter of its
// sample spacing inside `region` (xmin ymin xmax ymax, world): the level's own grid points, the
// cells' centres and between. Each point's miss is |out's level - (src's level + the finest
// level's change there)|, the change the level must follow within its bound (tin_error x the
// level's sample spacing).
struct LevelMiss {
  int level = 0;
  double bound = 0, worst = 0;
  size_t points = 0, over = 0;  // points looked at; those missing by more than the bound
  std::string worst_at;         // "(x, y)" of the worst
};
std::vector<LevelMiss> coarse_misses(const std::filesystem::path& src,
                                     const std::filesystem::path& out,
                                     const std::array<double, 4>& region);

}  // namespace r3dm::test
