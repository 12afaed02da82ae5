#include "compiler/coverage.h"

#include <algorithm>
#include <map>
#include <memory>

#include "compiler/crs.h"
#include "runtime/bounds.h"

namespace r3dm {

namespace {

std::string dataset_crs(const DatasetInfo& d) { return compound_crs(d.hcs, d.vcs); }

}  // namespace

std::string swapped_axes_hint(const std::vector<std::array<double, 3>>& points,
                              const CrsTransform& t, const Box3& extent) {
  std::vector<std::array<double, 3>> swapped = points;
  for (auto& p : swapped) std::swap(p[0], p[1]);
  std::string err;
  if (swapped.empty() || !t.apply(swapped, &err)) return "";
  for (const auto& p : swapped)
    if (p[0] < extent.min[0] || p[0] > extent.max[0] || p[1] < extent.min[1] ||
        p[1] > extent.max[1])
      return "";
  return "; with x and y swapped it would lie inside: are the coordinates in latitude, longitude "
         "order? GeoJSON "
         "and the manifest take x (easting, longitude) first";
}

void check_coverage(const Manifest& m, const DatasetInfo& ds, Diagnostics& diags) {
  // One PROJ transformation per source CRS, not per edit: creating one costs milliseconds, so
  // this keeps validate --dataset proportional to the edits with a small constant.
  std::map<std::string, std::unique_ptr<CrsTransform>> transforms;
  std::map<std::string, std::string> errors;
  auto transform = [&](const std::string& crs, std::string* err) -> const CrsTransform* {
    auto it = transforms.find(crs);
    if (it == transforms.end()) {
      std::string e;
      it = transforms.emplace(crs, CrsTransform::create(crs, ds.hcs, &e)).first;
      errors[crs] = e;
    }
    if (!it->second) *err = errors[crs];
    return it->second.get();
  };
  for (const Edit& e : m.edits) {
    if (!e.enabled) continue;
    const GroundPoints g = std::visit([](const auto& b) { return ground(b); }, e.body);
    const std::string crs = g.crs.empty() ? m.crs : g.crs;
    std::vector<std::array<double, 3>> pts;
    for (const Point2& q : g.points) pts.push_back({q[0], q[1], 0});
    if (pts.empty() || crs.empty()) continue;
    std::string err;
    // Horizontal only here: the dataset's hcs alone avoids vertical-grid requirements.
    const CrsTransform* t = transform(crs, &err);
    const std::vector<std::array<double, 3>> original = pts;
    if (!t || !t->apply(pts, &err)) {
      diags.error(e.loc, "edit '" + e.id + "': " + err);
      continue;
    }
    Bounds2 b;
    size_t inside = 0;
    for (const auto& p : pts) {
      b.add(p[0], p[1]);
      inside += p[0] >= ds.extent.min[0] && p[0] <= ds.extent.max[0] && p[1] >= ds.extent.min[1] &&
                p[1] <= ds.extent.max[1];
    }
    const bool overlaps = b.max[0] >= ds.extent.min[0] && b.min[0] <= ds.extent.max[0] &&
                          b.max[1] >= ds.extent.min[1] && b.min[1] <= ds.extent.max[1];
    char where[200];
    std::snprintf(where, sizeof where, "x %.2f..%.2f, y %.2f..%.2f", b.min[0], b.max[0], b.min[1],
                  b.max[1]);
    char ext[200];
    std::snprintf(ext, sizeof ext, "x %.2f..%.2f, y %.2f..%.2f", ds.extent.min[0], ds.extent.max[0],
                  ds.extent.min[1], ds.extent.max[1]);
    if (!overlaps)
      diags.error(e.loc, "edit '" + e.id + "' lies wholly outside the dataset (" + where + " in " +
                             dataset_crs(ds) + "; the dataset covers " + ext + ")" +
                             swapped_axes_hint(original, *t, ds.extent));
    else if (inside < pts.size())
      diags.warning(e.loc, "edit '" + e.id + "' lies partly outside the dataset (" + where +
                               "; the dataset covers " + ext + ")");
  }
}

}  // namespace r3dm
