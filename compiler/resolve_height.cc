// Heights the resolver computes once from the manifest and the finest terrain: absolute
// heights into the dataset's vertical CRS, and flatten targets from their height rules.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "compiler/footprint.h"
#include "compiler/region.h"
#include "compiler/resolver.h"
#include "runtime/bounds.h"
#include "runtime/kernels/ring_index.h"

namespace r3dm {

const CrsTransform* Resolver::transform(const std::string& from, const std::string& to,
                                        bool ballpark) {
  auto& t = transforms[{from, to, ballpark}];
  std::string err;
  if (!t) t = CrsTransform::create(from, to, &err, ballpark);
  return t.get();
}

std::optional<double> Resolver::absolute_height(double x, double y, double z, const Loc& at,
                                                bool dataset_xy) {
  const CrsInfo src = describe_crs(m.crs);
  if (!src.has_vertical) {
    if (!ds.info.vcs.empty()) {
      const std::string& v = ds.info.vcs;
      const bool code = is_crs_code(v);
      diags.warning(at, "the manifest CRS '" + m.crs +
                            "' has no vertical part: this height is taken as " +
                            (code ? v : describe_crs(v).name) + " (the dataset's)" +
                            (code ? "; say so with a compound CRS such as " + m.crs + "+" +
                                        v.substr(v.find(':') + 1)
                                  : std::string()));
    }
    return z;
  }
  if (ds.info.vcs.empty()) {
    diags.warning(at, "the dataset has no vertical CRS: this height is used as given");
    return z;
  }
  const CrsInfo dst = describe_crs(ds.info.vcs);
  if (src.vertical_name == dst.name) return z;  // same vertical datum: heights need no change
  std::string err;
  // (A resolved footprint's point goes back to the manifest's CRS, where the height is given.)
  std::vector<std::array<double, 3>> p{{x, y, 0}};
  if (const CrsTransform* back = dataset_xy ? transform(dataset_crs(), m.crs, true) : nullptr;
      back && back->apply(p, &err))
    x = p[0][0], y = p[0][1];
  const CrsTransform* t = transform(m.crs, dataset_crs(), false);
  p = {{x, y, z}};
  if (!t || !t->apply(p, &err)) {
    diags.error(at, "PROJ cannot transform heights from '" + src.vertical_name + "' to '" +
                        dst.name +
                        "' here (a geoid grid is probably missing; install proj-data or give "
                        "heights in " +
                        ds.info.vcs + ")");
    return std::nullopt;
  }
  return p[0][2];
}

// Finest terrain samples for a rule: along the boundary at the sample spacing (plane), or on a
// lattice inside plus the footprint's vertices (statistics).
bool Resolver::sample_terrain(const PlanEdit& e, HeightRule rule,
                              std::vector<std::array<double, 3>>& samples) {
  auto take = [&](double x, double y) {
    if (auto z = view.terrain(x, y)) samples.push_back({x, y, *z});
  };
  if (rule == HeightRule::kPlane) {
    for (const PlanPolygon& p : e.polygons)
      for (size_t i = 0; i < p.outer.size(); ++i) {
        const PlanPoint& a = p.outer[i];
        const PlanPoint& b = p.outer[(i + 1) % p.outer.size()];
        const int n =
            std::max(1, int(std::ceil(std::hypot(b[0] - a[0], b[1] - a[1]) / sample_spacing)));
        for (int s = 0; s < n; ++s) {
          const double t = double(s) / n;
          take(a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]));
        }
      }
    return samples.size() >= 3;
  }
  double area = 0;
  for (const PlanPolygon& p : e.polygons) area += std::fabs(signed_area(p.outer));
  const double d = std::max(sample_spacing, std::sqrt(area / 4e6));  // at most ~4 M samples
  for (const PlanPolygon& p : e.polygons) {
    Bounds2 b;
    b.add_all(p.outer);
    // in_polygon through ring indexes, the same answers: a linear test of every ring per
    // lattice point made a 100 000-vertex footprint take half a minute.
    const RingIndex outer(p.outer, d);
    std::vector<RingIndex> holes;
    holes.reserve(p.holes.size());
    for (const auto& h : p.holes) holes.emplace_back(h, d);
    auto inside = [&](const PlanPoint& q) {
      if (!outer.inside(q)) return false;
      for (const RingIndex& h : holes)
        if (h.inside(q)) return false;
      return true;
    };
    // A lattice aligned to the grid origin: results do not depend on the polygon's position.
    for (double y = (std::floor(b.min[1] / d) + 0.5) * d; y <= b.max[1]; y += d)
      for (double x = (std::floor(b.min[0] / d) + 0.5) * d; x <= b.max[0]; x += d)
        if (inside({x, y})) take(x, y);
    for (const PlanPoint& q : p.outer) take(q[0], q[1]);  // small footprints: vertices count
  }
  return !samples.empty();
}

namespace {

// z = a x + b y + c through the samples, least squares (centred for conditioning).
void fit_plane(const std::vector<std::array<double, 3>>& s, FlattenOp& op) {
  double mx = 0, my = 0;
  for (const auto& p : s) mx += p[0], my += p[1];
  mx /= double(s.size()), my /= double(s.size());
  Eigen::MatrixXd A(s.size(), 3);
  Eigen::VectorXd z(s.size());
  for (size_t i = 0; i < s.size(); ++i) {
    const auto r = Eigen::Index(i);
    A(r, 0) = s[i][0] - mx, A(r, 1) = s[i][1] - my, A(r, 2) = 1, z(r) = s[i][2];
  }
  const Eigen::Vector3d c = A.colPivHouseholderQr().solve(z);
  op.a = c(0);
  op.b = c(1);
  op.c = c(2) - c(0) * mx - c(1) * my;
}

double statistic(std::vector<double> zs, HeightRule rule) {
  std::sort(zs.begin(), zs.end());
  const size_t n = zs.size();
  switch (rule) {
    case HeightRule::kMin:
      return zs.front();
    case HeightRule::kMax:
      return zs.back();
    case HeightRule::kMedian:
      return n % 2 ? zs[n / 2] : 0.5 * (zs[n / 2 - 1] + zs[n / 2]);
    default: {
      double s = 0;
      for (double v : zs) s += v;
      return s / double(n);
    }
  }
}

}  // namespace

bool Resolver::target(const PlanEdit& e, FlattenOp& op, HeightRule rule, double value,
                      const Loc& at) {
  op.rule = rule;
  if (rule == HeightRule::kValue) {
    double cx = 0, cy = 0;
    for (const PlanPoint& q : e.polygons[0].outer) cx += q[0], cy += q[1];
    cx /= double(e.polygons[0].outer.size()), cy /= double(e.polygons[0].outer.size());
    auto z = absolute_height(cx, cy, value, at, true);  // (the polygon is resolved)
    if (!z) return false;
    op.c = *z;
    // A height far beyond every height the dataset has (more than its own range, and 50 m, past
    // it) is most often a length in another unit: 420 "m" meant as feet over 124..158 m ground.
    const double lo = ds.info.extent.min[2], hi = ds.info.extent.max[2];
    const double room = std::max(50.0, hi - lo);
    if (lo <= hi && (op.c > hi + room || op.c < lo - room)) {
      char b[200];
      std::snprintf(b, sizeof b,
                    "target %.2f m of '%s' lies %.0f m %s the dataset's heights "
                    "(%.2f .. %.2f m)",
                    op.c, e.id.c_str(), op.c > hi ? op.c - hi : lo - op.c,
                    op.c > hi ? "above" : "below", lo, hi);
      diags.warning(at, std::string(b) + (m.units == "m" ? "; is the manifest's units right "
                                                           "(units = \"ft\" for feet)?"
                                                         : ""));
    }
    return true;
  }
  std::vector<std::array<double, 3>> samples;
  const bool enough = sample_terrain(e, rule, samples);
  op.height_samples = samples.size();
  if (!enough) {
    diags.error(at, "cannot compute height \"" + word(rule) + "\" for '" + e.id +
                        "': no finest-level terrain under it");
    return false;
  }
  if (rule == HeightRule::kPlane) {
    fit_plane(samples, op);
    return true;
  }
  std::vector<double> zs;
  for (const auto& s : samples) zs.push_back(s[2]);
  op.c = statistic(std::move(zs), rule);
  return true;
}

}  // namespace r3dm
