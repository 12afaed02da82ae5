#pragma once
// Height operators of flatten and offset edits, evaluated at world positions: weight 1 inside
// the footprint, a C1 smoothstep across the blend band, 0 beyond (where z is left untouched).
#include <array>
#include <atomic>
#include <memory>
#include <mutex>
#include <vector>

#include "runtime/kernels/ring_index.h"

namespace r3dm {

// Points this close to a footprint's edge (metres) count as on it, so inside: the boundary
// insertion's snap distance (boundary_pass.h).
inline constexpr double kOnEdge = 1e-4;

struct HeightOp {
  enum class Kind { kFlatten, kOffset } kind = Kind::kFlatten;
  // Polygons: outer rings counter-clockwise, holes clockwise, not closed.
  std::vector<std::vector<std::array<double, 2>>> outers;
  std::vector<std::vector<std::vector<std::array<double, 2>>>> holes;  // per polygon
  double blend = 0;
  double a = 0, b = 0, c = 0;  // flatten target z = a x + b y + c
  double dz = 0;               // offset
  enum class Mode { kBoth, kCut, kFill } mode = Mode::kBoth;

  // 1 inside or within kOnEdge of the edge, smoothstep(1 - d / blend) at distance d < blend
  // outside, else 0.
  double weight(double x, double y) const;
  // The edited height; returns z itself (bit for bit) where the weight is 0.
  double apply(double x, double y, double z) const;
  // Whether (x, y) is inside the region the operator may change (footprint + blend).
  bool touches(double x, double y) const { return weight(x, y) > 0; }
  // A radius r such that every point closer than r to (x, y) touches(): 0 exactly where (x, y)
  // does not: the blend left beyond the point, plus, inside the footprint, its distance to the edge
  // (at least the index's reach where a large ring is indexed). Less than the exact radius by a
  // micrometre, so that rounding cannot make a point within it untouched: a walk may skip the
  // points within it without evaluating them.
  double touch_radius(double x, double y) const;
  // Whether (x, y) lies inside one of the polygons (less its holes), and the squared distance to
  // the nearest ring of any polygon: exact below max(blend, kOnEdge)^2; where a large ring is
  // indexed, at least that beyond (ring_index.h).
  struct Place {
    bool inside = false;
    double d2 = 1e300;
  };
  Place place(double x, double y) const { return locate(x, y, true); }
  // xmin ymin xmax ymax of footprint + max(blend, kOnEdge): where the weight may be > 0.
  std::array<double, 4> bounds() const;

  // Rings of at least this many points are indexed (ring_index.h) on the first weight() call:
  // the same weights, at a cost that does not grow with the ring. Change the rings only before
  // that call (a copy of the operator indexes afresh).
  static constexpr size_t kIndexFrom = 64;

 private:
  // place(); without `distance_inside` it stops at the first polygon that holds the point (the
  // weight is 1 there whatever the distances), d2 then covering the polygons before it only.
  Place locate(double x, double y, bool distance_inside) const;
  // The weight of a point outside every polygon at squared distance d2 from the nearest ring.
  double weight_outside(double d2) const;

  struct Indexes {
    std::vector<std::unique_ptr<RingIndex>> outers;              // nullptr: a small ring
    std::vector<std::vector<std::unique_ptr<RingIndex>>> holes;  // per polygon
  };
  // Built once, thread-safely; a copy or assignment starts without one.
  struct Lazy {
    Lazy() = default;
    Lazy(const Lazy&) {}
    Lazy& operator=(const Lazy&) {
      ready.store(nullptr);
      owned.reset();
      return *this;
    }
    std::atomic<const Indexes*> ready{nullptr};
    std::mutex mu;
    std::unique_ptr<Indexes> owned;
  };
  mutable Lazy lazy_;
  const Indexes& indexes() const;
};

}  // namespace r3dm
