#pragma once
// Axis-aligned bounds grown point by point: the one place for the min/max loops that boxes of
// footprints, models and meshes are made with. Empty until the first point.
#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>
#include <limits>

namespace r3dm {

struct Bounds2 {
  double min[2] = {std::numeric_limits<double>::infinity(),
                   std::numeric_limits<double>::infinity()};
  double max[2] = {-std::numeric_limits<double>::infinity(),
                   -std::numeric_limits<double>::infinity()};

  void add(double x, double y) {
    min[0] = std::min(min[0], x), max[0] = std::max(max[0], x);
    min[1] = std::min(min[1], y), max[1] = std::max(max[1], y);
  }
  void add(const std::array<double, 2>& p) { add(p[0], p[1]); }
  template <class Points>
  void add_all(const Points& ps) {
    for (const auto& p : ps) add(p[0], p[1]);
  }
  bool empty() const { return min[0] > max[0]; }
  // xmin ymin xmax ymax, grown by `d` on every side.
  std::array<double, 4> box(double d = 0) const {
    return {min[0] - d, min[1] - d, max[0] + d, max[1] + d};
  }
};

struct Bounds3 {
  double min[3] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                   std::numeric_limits<double>::infinity()};
  double max[3] = {-std::numeric_limits<double>::infinity(),
                   -std::numeric_limits<double>::infinity(),
                   -std::numeric_limits<double>::infinity()};

  void add(double x, double y, double z) {
    const double p[3] = {x, y, z};
    for (int k = 0; k < 3; ++k) min[k] = std::min(min[k], p[k]), max[k] = std::max(max[k], p[k]);
  }
  bool empty() const { return min[0] > max[0]; }
  // The largest of the three extents.
  double max_extent() const {
    return std::max({max[0] - min[0], max[1] - min[1], max[2] - min[2]});
  }
};

// The distance from `c` to the farthest corner of `box` (xmin ymin zmin xmax ymax zmax): the
// radius of the sphere about c that holds the box.
inline double farthest_corner(const std::array<double, 3>& c, const std::array<double, 6>& box) {
  double far = 0;
  for (double x : {box[0], box[3]})
    for (double y : {box[1], box[4]})
      for (double z : {box[2], box[5]})
        far = std::max(far, std::sqrt((x - c[0]) * (x - c[0]) + (y - c[1]) * (y - c[1]) +
                                      (z - c[2]) * (z - c[2])));
  return far;
}

// The least float not below v: a radius stored as a float that still holds what v holds.
inline float float_at_least(double v) {
  float f = float(v);
  if (double(f) < v) f = std::nextafter(f, FLT_MAX);
  return f;
}

}  // namespace r3dm
