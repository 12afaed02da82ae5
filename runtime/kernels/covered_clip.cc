#include "runtime/kernels/covered_clip.h"

#include <algorithm>
#include <cmath>

#include "runtime/kernels/geom2.h"

namespace r3dm {
namespace {

using P = std::array<double, 2>;

// Closer than this (metres) to a footprint's ring is on it: neither a cut missed by rounding
// nor a part along the edge can then be taken for hidden.
constexpr double kNear = 1e-6;

// Parameters along p -> q where it meets the edges of ring r: proper crossings, touches (a
// little beyond the edge's ends too: an extra cut is harmless, a missed one is not), and where a
// ring vertex lies on the segment (a corner on it, an edge along it, rounding or not).
void ring_cuts(const P& p, const P& q, const std::vector<P>& r, std::vector<double>& cuts) {
  const double dx = q[0] - p[0], dy = q[1] - p[1], len2 = dx * dx + dy * dy;
  if (!(len2 > 0)) return;
  for (size_t i = 0; i < r.size(); ++i) {
    const P& a = r[i];
    const P& b = r[(i + 1) % r.size()];
    const double ex = b[0] - a[0], ey = b[1] - a[1];
    const double den = dx * ey - dy * ex;
    if (den != 0) {
      const double t = ((a[0] - p[0]) * ey - (a[1] - p[1]) * ex) / den;
      const double u = ((a[0] - p[0]) * dy - (a[1] - p[1]) * dx) / den;
      if (t > 0 && t < 1 && u >= -1e-9 && u <= 1 + 1e-9) cuts.push_back(t);
    }
    const double t = ((a[0] - p[0]) * dx + (a[1] - p[1]) * dy) / len2;
    if (t > 0 && t < 1 && seg_dist2(a, p, q) < kNear * kNear) cuts.push_back(t);
  }
}

// Strictly inside op's footprint (its polygons less their holes), farther than kNear from
// every ring: where the footprint hides a boundary whatever the rounding (on its edge, or
// within kOnEdge outside, it does not: a visible edge along it must stay).
bool deep_inside(const P& x, const HeightOp& op) {
  const HeightOp::Place at = op.place(x[0], x[1]);
  return at.inside && at.d2 > kNear * kNear;
}

// Inside or on op's footprint (within kNear of a ring): where a hidden piece may end.
bool inside_or_on(const P& x, const HeightOp& op) {
  const HeightOp::Place at = op.place(x[0], x[1]);
  return at.inside || at.d2 <= kNear * kNear;
}

// The parts of segment s that op's footprint does not hide, appended to `out`. A part between
// two cuts is hidden when its ends are inside or on the footprint and its points at a quarter,
// a half and three quarters are deep inside: so a missed cut, or a part along the footprint's
// edge, keeps the part (a few vertices more), never drops a visible one.
void clip_one(const ClipSegment& s, const HeightOp& op, std::vector<ClipSegment>& out) {
  const P& p = s[0];
  const P& q = s[1];
  std::vector<double> cuts{0.0, 1.0};
  for (size_t k = 0; k < op.outers.size(); ++k) {
    ring_cuts(p, q, op.outers[k], cuts);
    if (k < op.holes.size())
      for (const auto& h : op.holes[k]) ring_cuts(p, q, h, cuts);
  }
  std::sort(cuts.begin(), cuts.end());
  auto at = [&](double t) { return P{p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])}; };
  const double len = std::hypot(q[0] - p[0], q[1] - p[1]);
  double from = -1;  // start of the kept run being built (-1: none)
  for (size_t i = 0; i + 1 < cuts.size(); ++i) {
    const double t0 = cuts[i], t1 = cuts[i + 1];
    bool hidden = inside_or_on(at(t0), op) && inside_or_on(at(t1), op);
    for (double f : {0.25, 0.5, 0.75}) hidden = hidden && deep_inside(at(t0 + f * (t1 - t0)), op);
    if (!hidden && from < 0) from = t0;
    if (hidden && from >= 0) {
      if ((t0 - from) * len > 1e-9) out.push_back({from == 0 ? p : at(from), at(t0)});
      from = -1;
    }
  }
  if (from >= 0 && (1 - from) * len > 1e-9) out.push_back({from == 0 ? p : at(from), q});
}

bool boxes_meet(const ClipSegment& s, const std::array<double, 4>& b) {
  return std::max(s[0][0], s[1][0]) >= b[0] && std::min(s[0][0], s[1][0]) <= b[2] &&
         std::max(s[0][1], s[1][1]) >= b[1] && std::min(s[0][1], s[1][1]) <= b[3];
}

}  // namespace

bool overwrites_inside(const HeightOp& op) {
  return op.kind == HeightOp::Kind::kFlatten && op.mode == HeightOp::Mode::kBoth;
}

std::vector<std::vector<ClipSegment>> clip_covered(
    const std::vector<const std::vector<ClipSegment>*>& segments,
    const std::vector<const HeightOp*>& ops) {
  const size_t n = segments.size();
  std::vector<std::array<double, 4>> bounds(n);
  std::vector<uint8_t> hides(n, 0);
  for (size_t j = 0; j < n; ++j)
    if (j < ops.size() && ops[j] && overwrites_inside(*ops[j]))
      hides[j] = 1, bounds[j] = ops[j]->bounds();
  std::vector<std::vector<ClipSegment>> out(n);
  std::vector<ClipSegment> cur, next;
  for (size_t i = 0; i < n; ++i) {
    if (!segments[i]) continue;
    for (const ClipSegment& s : *segments[i]) {
      cur.assign(1, s);
      for (size_t j = i + 1; j < n && !cur.empty(); ++j) {
        if (!hides[j]) continue;
        next.clear();
        for (const ClipSegment& c : cur)
          if (boxes_meet(c, bounds[j]))
            clip_one(c, *ops[j], next);
          else
            next.push_back(c);
        cur.swap(next);
      }
      out[i].insert(out[i].end(), cur.begin(), cur.end());
    }
  }
  return out;
}

}  // namespace r3dm
