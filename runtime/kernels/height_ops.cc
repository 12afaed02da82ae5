#include "runtime/kernels/height_ops.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "runtime/kernels/geom2.h"

namespace r3dm {

namespace {
using Ring = std::vector<std::array<double, 2>>;

double dist2_ring(double x, double y, const Ring& r) {
  double best = 1e300;
  for (size_t i = 0; i < r.size(); ++i) {
    best = std::min(best, seg_dist2({x, y}, r[i], r[(i + 1) % r.size()]));
  }
  return best;
}
}  // namespace

const HeightOp::Indexes& HeightOp::indexes() const {
  if (const Indexes* i = lazy_.ready.load(std::memory_order_acquire)) return *i;
  std::lock_guard<std::mutex> lock(lazy_.mu);
  if (const Indexes* i = lazy_.ready.load(std::memory_order_acquire)) return *i;
  // Distances matter only below max(blend, kOnEdge): beyond it the weight is 0 either way.
  const double reach = std::max(blend, kOnEdge);
  auto index = [&](const Ring& r) {
    return r.size() >= kIndexFrom ? std::make_unique<RingIndex>(r, reach) : nullptr;
  };
  auto built = std::make_unique<Indexes>();
  for (size_t p = 0; p < outers.size(); ++p) {
    built->outers.push_back(index(outers[p]));
    built->holes.emplace_back();
    for (const Ring& h : holes[p]) built->holes.back().push_back(index(h));
  }
  lazy_.owned = std::move(built);
  lazy_.ready.store(lazy_.owned.get(), std::memory_order_release);
  return *lazy_.owned;
}

HeightOp::Place HeightOp::locate(double x, double y, bool distance_inside) const {
  const Indexes& ix = indexes();
  auto in = [&](const RingIndex* i, const Ring& r) {
    return i ? i->inside({x, y}) : point_in_ring({x, y}, r);
  };
  // An index gives the exact distance below the reach and at least the reach beyond it, where
  // the weight is 0 whatever the exact value.
  auto dist2 = [&](const RingIndex* i, const Ring& r) {
    return i ? i->dist2({x, y}) : dist2_ring(x, y, r);
  };
  Place at;
  for (size_t p = 0; p < outers.size(); ++p) {
    bool inside = in(ix.outers[p].get(), outers[p]);
    for (size_t h = 0; h < holes[p].size(); ++h)
      inside = inside && !in(ix.holes[p][h].get(), holes[p][h]);
    at.inside = at.inside || inside;
    if (at.inside && !distance_inside) return at;
    at.d2 = std::min(at.d2, dist2(ix.outers[p].get(), outers[p]));
    for (size_t h = 0; h < holes[p].size(); ++h)
      at.d2 = std::min(at.d2, dist2(ix.holes[p][h].get(), holes[p][h]));
  }
  return at;
}

double HeightOp::weight_outside(double d2) const {
  // On the edge (the vertices a boundary insertion put there, up to its snap distance off the
  // line): inside, so that a footprint without blend has its edge at the target too, whichever
  // way the even-odd test happens to fall for a point on the line.
  if (d2 <= kOnEdge * kOnEdge) return 1.0;
  if (blend <= 0 || d2 >= blend * blend) return 0.0;
  const double t = 1.0 - std::sqrt(d2) / blend;
  return t * t * (3 - 2 * t);
}

double HeightOp::weight(double x, double y) const {
  const Place at = locate(x, y, false);
  return at.inside ? 1.0 : weight_outside(at.d2);
}

double HeightOp::touch_radius(double x, double y) const {
  const Place at = place(x, y);
  const double reach = std::max(blend, kOnEdge);
  // (An index reports distances beyond its reach as the reach or more: the reach, then.)
  const double d = std::min(std::sqrt(at.d2), 1e300);
  constexpr double kMargin = 1e-6;
  // Inside: the points up to the edge, then the band (or the edge's own kOnEdge) beyond it.
  if (at.inside) return std::max(0.0, std::min(d, reach) + reach - kMargin);
  if (!(weight_outside(at.d2) > 0)) return 0.0;
  // Outside within the band: what is left of it (the point itself at least, a touched point's
  // radius is never 0).
  return std::max(reach - d - kMargin, std::numeric_limits<double>::min());
}

double HeightOp::apply(double x, double y, double z) const {
  const double w = weight(x, y);
  if (w <= 0) return z;
  if (kind == Kind::kOffset) return w == 1.0 ? z + dz : z + w * dz;
  const double t = a * x + b * y + c;
  if ((mode == Mode::kCut && t >= z) || (mode == Mode::kFill && t <= z)) return z;
  return w == 1.0 ? t : z + w * (t - z);
}

std::array<double, 4> HeightOp::bounds() const {
  std::array<double, 4> r{1e300, 1e300, -1e300, -1e300};
  for (const Ring& o : outers)
    for (const auto& p : o)
      r = {std::min(r[0], p[0]), std::min(r[1], p[1]), std::max(r[2], p[0]), std::max(r[3], p[1])};
  const double g = std::max(blend, kOnEdge);  // (weight() is 1 up to kOnEdge out)
  return {r[0] - g, r[1] - g, r[2] + g, r[3] + g};
}

}  // namespace r3dm
