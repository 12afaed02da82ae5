#include "compiler/resolve.h"

#include <osg/Geode>
#include <osg/Matrixd>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "compiler/coverage.h"
#include "compiler/crs.h"
#include "compiler/footprint.h"
#include "compiler/dataset_view.h"
#include "compiler/region.h"
#include "runtime/dataset.h"
#include "runtime/input_file.h"
#include "runtime/kernels/tin_locator.h"
#include "runtime/model_io.h"
#include "runtime/crs_name.h"
#include "runtime/sha256.h"
#include "runtime/tile_io.h"

namespace r3dm {

namespace fs = std::filesystem;

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string loc_text(const Loc& l) {
  return (l.file ? l.file->path : std::string()) + ":" + std::to_string(l.line) + ":" + std::to_string(l.col);
}

// ---- the resolver --------------------------------------------------------------------------

struct Resolver {
  const Manifest& m;
  // Files osgDB opens for a model or patch stay in the manifest's folder unless allowed.
  ModelReadOptions model_options() const {
    if (m.allow_outside_paths) return {};
    const fs::path dir = fs::path(m.path).parent_path();
    return {real_path(dir.empty() ? fs::path(".") : dir)};
  }
  const Dataset& ds;
  Diagnostics& diags;
  DatasetView view;
  std::map<std::string, std::unique_ptr<CrsTransform>> to_dataset;  // 2-D, by source CRS
  std::vector<Loc> locs;                                            // per plan edit
  double sample_spacing = 1.0;

  std::string dataset_crs() const { return ds.info.vcs.empty() ? ds.info.hcs : ds.info.hcs + "+" + ds.info.vcs; }

  const CrsTransform* horizontal(const std::string& from, const Loc& at) {
    auto it = to_dataset.find(from);
    if (it == to_dataset.end()) {
      std::string err;
      it = to_dataset.emplace(from, CrsTransform::create(from, ds.info.hcs, &err)).first;
      if (!it->second) diags.error(at, err);
    }
    return it->second.get();
  }

  bool transform_polygons(const Footprint& fp, std::vector<PlanPolygon>& out, const Loc& at) {
    const std::string from = fp.crs.empty() ? m.crs : fp.crs;
    const CrsTransform* t = horizontal(from, at);
    if (!t) return false;
    auto ring = [&](const Ring& r, std::vector<PlanPoint>& o) {
      std::vector<std::array<double, 3>> pts;
      for (const Point2& p : r) pts.push_back({p[0], p[1], 0});
      std::string err;
      if (!t->apply(pts, &err)) {
        diags.error(at, err);
        return false;
      }
      for (const auto& p : pts) o.push_back({p[0], p[1]});
      // A transformation may mirror (rare axis conventions): keep the orientation contract.
      return true;
    };
    for (const Polygon& p : fp.polygons) {
      PlanPolygon q;
      if (!ring(p.outer, q.outer)) return false;
      if (signed_area(q.outer) < 0) std::reverse(q.outer.begin(), q.outer.end());
      for (const Ring& h : p.holes) {
        q.holes.emplace_back();
        if (!ring(h, q.holes.back())) return false;
        if (signed_area(q.holes.back()) > 0) std::reverse(q.holes.back().begin(), q.holes.back().end());
      }
      out.push_back(std::move(q));
    }
    return true;
  }

  // An absolute height from the manifest into the dataset's vertical CRS at a position.
  std::optional<double> absolute_height(double x, double y, double z, const Loc& at) {
    const CrsInfo src = describe_crs(m.crs);
    if (!src.has_vertical) {
      if (!ds.info.vcs.empty())
        diags.warning(at, "the manifest CRS '" + m.crs + "' has no vertical part: this height is taken as " + ds.info.vcs +
                              " (the dataset's); say so with a compound CRS such as " + m.crs + "+" +
                              ds.info.vcs.substr(ds.info.vcs.find(':') + 1));
      return z;
    }
    if (ds.info.vcs.empty()) {
      diags.warning(at, "the dataset has no vertical CRS: this height is used as given");
      return z;
    }
    const CrsInfo dst = describe_crs(ds.info.vcs);
    if (src.vertical_name == dst.name) return z;  // same vertical datum: heights need no change
    std::string err;
    auto t = CrsTransform::create(m.crs, dataset_crs(), &err, false);
    std::vector<std::array<double, 3>> p{{x, y, z}};
    if (!t || !t->apply(p, &err)) {
      diags.error(at, "PROJ cannot transform heights from '" + src.vertical_name + "' to '" + dst.name +
                          "' here (a geoid grid is probably missing; install proj-data or give heights in " + ds.info.vcs + ")");
      return std::nullopt;
    }
    return p[0][2];
  }

  void influence(PlanEdit& e) {
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    for (const PlanPolygon& p : e.polygons)
      for (const PlanPoint& q : p.outer) x0 = std::min(x0, q[0]), x1 = std::max(x1, q[0]), y0 = std::min(y0, q[1]), y1 = std::max(y1, q[1]);
    e.bbox = {x0 - e.blend, y0 - e.blend, x1 + e.blend, y1 + e.blend};
  }

  // Affected existing tiles per level, from the finest up to `coarsest`; reports outside.
  // "; with x and y swapped ..." when the footprint of `ed` would fall inside swapped.
  std::string outside_hint(const Edit* ed) {
    const Footprint* fp = !ed ? nullptr : ed->kind == "flatten" ? &ed->flatten.footprint : ed->kind == "offset" ? &ed->offset.footprint : nullptr;
    if (!fp) return "";
    const auto it = to_dataset.find(fp->crs.empty() ? m.crs : fp->crs);
    if (it == to_dataset.end() || !it->second) return "";
    std::vector<std::array<double, 3>> pts;
    for (const Polygon& p : fp->polygons)
      for (const Point2& q : p.outer) pts.push_back({q[0], q[1], 0});
    return swapped_axes_hint(pts, *it->second, ds.info.extent);
  }

  bool tiles(PlanEdit& e, int coarsest, const Loc& at, const Edit* ed = nullptr) {
    const TileGrid& g = ds.info.grid;
    e.tiles_per_level.assign(size_t(g.leaf_level - ds.info.root_level + 1), {});
    size_t candidates_leaf = 0, existing_leaf = 0;
    for (int L = g.leaf_level; L >= ds.info.root_level; --L) {
      if (L < coarsest) break;
      const TileKey a = g.key_at(L, e.bbox[0], e.bbox[1]), b = g.key_at(L, e.bbox[2], e.bbox[3]);
      auto& out = e.tiles_per_level[size_t(L - ds.info.root_level)];
      for (int64_t y = a.y; y <= b.y; ++y)
        for (int64_t x = a.x; x <= b.x; ++x) {
          const TileKey k{L, x, y};
          if (!square_touches(e.polygons, g.min_x(k), g.min_y(k), g.max_x(k), g.max_y(k), e.blend)) continue;
          const bool ok = view.exists(k);
          if (L == g.leaf_level) {
            // Only the footprint itself counts for "outside"; a blend band may hang over the edge.
            if (square_touches(e.polygons, g.min_x(k), g.min_y(k), g.max_x(k), g.max_y(k), 0)) {
              ++candidates_leaf;
              existing_leaf += ok;
            }
          }
          if (ok) out.push_back(k);
        }
    }
    const std::string what = e.kind == "model" ? "model" : "edit";
    char ext[160];
    std::snprintf(ext, sizeof ext, "x %.2f..%.2f, y %.2f..%.2f", ds.info.extent.min[0], ds.info.extent.max[0],
                  ds.info.extent.min[1], ds.info.extent.max[1]);
    if (existing_leaf == 0) {
      diags.error(at, what + " '" + e.id + "' lies wholly outside the dataset (no finest-level tile under it; the dataset covers " + ext + " in " + crs_display_name(ds.info.hcs) + ")" + outside_hint(ed));
      return false;
    }
    if (existing_leaf < candidates_leaf)
      diags.warning(at, what + " '" + e.id + "' lies partly outside the dataset: " + std::to_string(candidates_leaf - existing_leaf) +
                            " of its " + std::to_string(candidates_leaf) + " finest-level tiles do not exist");
    return true;
  }

  // min/max/mean/median inside, or the least-squares plane along the boundary.
  bool target(PlanEdit& e, HeightRule rule, double value, const Loc& at) {
    static const char* names[] = {"value", "min", "max", "mean", "median", "plane"};
    e.height_rule = names[int(rule)];
    if (rule == HeightRule::kValue) {
      double cx = 0, cy = 0;
      for (const PlanPoint& q : e.polygons[0].outer) cx += q[0], cy += q[1];
      cx /= double(e.polygons[0].outer.size()), cy /= double(e.polygons[0].outer.size());
      auto z = absolute_height(cx, cy, value, at);
      if (!z) return false;
      e.plane_c = *z;
      return true;
    }
    std::vector<std::array<double, 3>> samples;
    if (rule == HeightRule::kPlane) {
      for (const PlanPolygon& p : e.polygons)
        for (size_t i = 0; i < p.outer.size(); ++i) {
          const PlanPoint& a = p.outer[i];
          const PlanPoint& b = p.outer[(i + 1) % p.outer.size()];
          const double len = std::hypot(b[0] - a[0], b[1] - a[1]);
          const int n = std::max(1, int(std::ceil(len / sample_spacing)));
          for (int s = 0; s < n; ++s) {
            const double t = double(s) / n, x = a[0] + t * (b[0] - a[0]), y = a[1] + t * (b[1] - a[1]);
            if (auto z = view.terrain(x, y)) samples.push_back({x, y, *z});
          }
        }
    } else {
      double area = 0;
      for (const PlanPolygon& p : e.polygons) area += std::fabs(signed_area(p.outer));
      const double d = std::max(sample_spacing, std::sqrt(area / 4e6));  // at most ~4 million samples
      for (const PlanPolygon& p : e.polygons) {
        double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
        for (const PlanPoint& q : p.outer) x0 = std::min(x0, q[0]), x1 = std::max(x1, q[0]), y0 = std::min(y0, q[1]), y1 = std::max(y1, q[1]);
        // A lattice aligned to the dataset grid origin, so results do not depend on the polygon's position.
        for (double y = (std::floor(y0 / d) + 0.5) * d; y <= y1; y += d)
          for (double x = (std::floor(x0 / d) + 0.5) * d; x <= x1; x += d)
            if (in_polygon({x, y}, p))
              if (auto z = view.terrain(x, y)) samples.push_back({x, y, *z});
        for (const PlanPoint& q : p.outer)  // small footprints: the vertices count too
          if (auto z = view.terrain(q[0], q[1])) samples.push_back({q[0], q[1], *z});
      }
    }
    e.height_samples = samples.size();
    if (samples.size() < (rule == HeightRule::kPlane ? 3u : 1u)) {
      diags.error(at, "cannot compute height \"" + std::string(names[int(rule)]) + "\" for '" + e.id + "': no finest-level terrain under it");
      return false;
    }
    if (rule == HeightRule::kPlane) {
      double mx = 0, my = 0;
      for (const auto& s : samples) mx += s[0], my += s[1];
      mx /= double(samples.size()), my /= double(samples.size());
      Eigen::MatrixXd A(samples.size(), 3);
      Eigen::VectorXd z(samples.size());
      for (size_t i = 0; i < samples.size(); ++i) A(Eigen::Index(i), 0) = samples[i][0] - mx, A(Eigen::Index(i), 1) = samples[i][1] - my, A(Eigen::Index(i), 2) = 1, z(Eigen::Index(i)) = samples[i][2];
      const Eigen::Vector3d c = A.colPivHouseholderQr().solve(z);
      e.plane_a = c(0);
      e.plane_b = c(1);
      e.plane_c = c(2) - c(0) * mx - c(1) * my;
      return true;
    }
    std::vector<double> zs;
    for (const auto& s : samples) zs.push_back(s[2]);
    std::sort(zs.begin(), zs.end());
    if (rule == HeightRule::kMin) e.plane_c = zs.front();
    else if (rule == HeightRule::kMax) e.plane_c = zs.back();
    else if (rule == HeightRule::kMedian) e.plane_c = zs.size() % 2 ? zs[zs.size() / 2] : 0.5 * (zs[zs.size() / 2 - 1] + zs[zs.size() / 2]);
    else {
      double s = 0;
      for (double v : zs) s += v;
      e.plane_c = s / double(zs.size());
    }
    return true;
  }

  void add(PlanEdit e, const Loc& at, std::vector<PlanEdit>& out) {
    out.push_back(std::move(e));
    locs.push_back(at);
  }

  bool height_edit(const Edit& ed, std::vector<PlanEdit>& out) {
    PlanEdit e;
    e.id = ed.id;
    e.kind = ed.kind;
    e.source = loc_text(ed.loc);
    const Footprint& fp = ed.kind == "flatten" ? ed.flatten.footprint : ed.offset.footprint;
    if (!transform_polygons(fp, e.polygons, ed.loc) || e.polygons.empty()) return false;
    if (ed.kind == "flatten") {
      e.blend = ed.flatten.blend;
      e.mode = ed.flatten.mode;
      e.propagate = ed.flatten.propagate;
    } else {
      e.blend = ed.offset.blend;
      e.propagate = ed.offset.propagate;
      e.dz = ed.offset.dz;
    }
    influence(e);
    if (!tiles(e, ds.info.root_level, ed.loc, &ed)) return false;
    if (ed.kind == "flatten" && !target(e, ed.flatten.rule, ed.flatten.height, ed.loc)) return false;
    add(std::move(e), ed.loc, out);
    return true;
  }

  bool model_edit(const Edit& ed, std::vector<PlanEdit>& out) {
    const ModelEdit& mo = ed.model;
    PlanEdit e;
    e.id = ed.id;
    e.kind = "model";
    e.source = loc_text(ed.loc);
    e.model_file = mo.source;
    auto node = read_model(mo.source, model_options());
    if (!node.ok()) {
      diags.error(ed.loc, node.status().message());
      return false;
    }
    auto bounds = model_bounds(**node);
    if (!bounds.ok()) {
      diags.error(ed.loc, mo.source_text + ": " + bounds.status().message());
      return false;
    }
    // Position and heading into the dataset CRS.
    const CrsTransform* t = horizontal(m.crs, ed.loc);
    if (!t) return false;
    std::vector<std::array<double, 3>> p{{mo.position[0], mo.position[1], 0}};
    std::string err;
    if (!t->apply(p, &err)) {
      diags.error(ed.loc, err);
      return false;
    }
    double heading = mo.heading;
    if (describe_crs(m.crs).geographic) {
      // True north to grid north: the grid bearing of a short step north at the position.
      std::vector<std::array<double, 3>> q{{mo.position[0], mo.position[1] + 1e-5, 0}};
      if (t->apply(q, &err)) heading += std::atan2(q[0][0] - p[0][0], q[0][1] - p[0][1]) * 180 / kPi;
    }
    e.grid_heading = heading;
    double z = mo.position[2];
    if (mo.z_terrain) {
      auto tz = view.terrain(p[0][0], p[0][1]);
      if (!tz) {
        diags.error(ed.loc, "model '" + ed.id + "': no finest-level terrain under its position to clamp z = \"terrain\" to");
        return false;
      }
      z = *tz;
      e.z_from_terrain = true;
    } else {
      auto az = absolute_height(mo.position[0], mo.position[1], mo.position[2], ed.loc);
      if (!az) return false;
      z = *az;
    }
    z += mo.z_offset;
    e.position = {p[0][0], p[0][1], z};
    // model -> dataset: translate * heading * pitch * roll * anchor * scale * up axis.
    osg::Matrixd up = mo.up_axis == "y" ? osg::Matrixd::rotate(kPi / 2, osg::Vec3d(1, 0, 0)) : osg::Matrixd::identity();
    osg::Matrixd scale = osg::Matrixd::scale(mo.scale[0], mo.scale[1], mo.scale[2]);
    osg::Matrixd pre = up * scale;  // OSG multiplies row vectors: v * up * scale
    double bx0 = 1e300, by0 = 1e300, bz0 = 1e300, bx1 = -1e300, by1 = -1e300;
    for (int c = 0; c < 8; ++c) {
      const osg::Vec3d v = osg::Vec3d(c & 1 ? bounds->max[0] : bounds->min[0], c & 2 ? bounds->max[1] : bounds->min[1],
                                      c & 4 ? bounds->max[2] : bounds->min[2]) * pre;
      bx0 = std::min(bx0, v.x()), bx1 = std::max(bx1, v.x()), by0 = std::min(by0, v.y()), by1 = std::max(by1, v.y()), bz0 = std::min(bz0, v.z());
    }
    osg::Matrixd anchor = mo.anchor == "base-center" ? osg::Matrixd::translate(-0.5 * (bx0 + bx1), -0.5 * (by0 + by1), -bz0)
                                                     : osg::Matrixd::identity();
    const double deg = kPi / 180;
    osg::Matrixd rot = osg::Matrixd::rotate(mo.roll * deg, osg::Vec3d(1, 0, 0)) * osg::Matrixd::rotate(-mo.pitch * deg, osg::Vec3d(0, 1, 0)) *
                       osg::Matrixd::rotate((90.0 - heading) * deg, osg::Vec3d(0, 0, 1));
    osg::Matrixd M = pre * anchor * rot * osg::Matrixd::translate(e.position[0], e.position[1], e.position[2]);
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) e.placement[size_t(c * 4 + r)] = M(r, c);  // column-major, column-vector convention
    // Footprint: convex hull of the transformed bounding box corners.
    std::vector<PlanPoint> pts;
    double ztop = -1e300, zbot = 1e300;
    for (int c = 0; c < 8; ++c) {
      const osg::Vec3d v = osg::Vec3d(c & 1 ? bounds->max[0] : bounds->min[0], c & 2 ? bounds->max[1] : bounds->min[1],
                                      c & 4 ? bounds->max[2] : bounds->min[2]) * M;
      pts.push_back({v.x(), v.y()});
      ztop = std::max(ztop, v.z()), zbot = std::min(zbot, v.z());
    }
    PlanPolygon hull;
    hull.outer = convex_hull(pts);
    e.polygons = {hull};
    influence(e);
    // Coarsest level: given, or where the model shrinks below about one texel.
    const double size = std::max({e.bbox[2] - e.bbox[0], e.bbox[3] - e.bbox[1], ztop - zbot});
    int coarsest = mo.min_level;
    if (coarsest < 0) {
      coarsest = ds.info.grid.leaf_level;
      while (coarsest > ds.info.root_level && size >= ds.info.resolution(coarsest - 1)) --coarsest;
    }
    coarsest = std::max(coarsest, ds.info.root_level);
    e.min_level = coarsest;
    e.simplify_ratio = mo.simplify_ratio;
    e.simplify_error = mo.simplify_error;
    e.clear = mo.clear.has_value();
    if (mo.clear) {
      PlanEdit c;
      c.id = ed.id + ":clear";
      c.kind = "flatten";
      c.source = e.source;
      c.mode = mo.clear->mode;
      c.blend = mo.clear->blend;
      PlanPolygon grown;
      grown.outer = grow_convex(hull.outer, mo.clear->margin);
      c.polygons = {grown};
      influence(c);
      if (!tiles(c, ds.info.root_level, ed.loc)) return false;
      if (!target(c, mo.clear->rule, mo.clear->height, ed.loc)) return false;
      // The model sits on the cleared ground when its z came from the terrain.
      if (mo.z_terrain) {
        const double dzc = c.plane_a * e.position[0] + c.plane_b * e.position[1] + c.plane_c - (e.position[2] - mo.z_offset);
        e.position[2] += dzc;
        M = M * osg::Matrixd::translate(0, 0, dzc);
        for (int r = 0; r < 4; ++r)
          for (int cc = 0; cc < 4; ++cc) e.placement[size_t(cc * 4 + r)] = M(r, cc);
      }
      add(std::move(c), ed.loc, out);
    }
    // Tiles of every level: levels coarser than min_level get no geometry, but their bounds
    // (PagedLOD spheres, descriptor boxes) must still contain the model's finer copies.
    if (!tiles(e, ds.info.root_level, ed.loc)) return false;
    add(std::move(e), ed.loc, out);
    return true;
  }

  // A sculpted extract: its tile groups, checked against the dataset, become the patched
  // finest tiles; every ancestor follows by propagation.
  bool patch_edit(const Edit& ed, std::vector<PlanEdit>& out) {
    const PatchEdit& pa = ed.patch;
    auto node = read_model(pa.source, model_options());
    if (!node.ok()) {
      diags.error(ed.loc, node.status().message());
      return false;
    }
    struct Names : osg::NodeVisitor {
      Names() : osg::NodeVisitor(TRAVERSE_ALL_CHILDREN) {}
      void apply(osg::Node& n) override {
        add(n);
        traverse(n);
      }
      void apply(osg::Geode& g) override {
        add(g);
        for (unsigned i = 0; i < g.getNumDrawables(); ++i) names.insert(g.getDrawable(i)->getName());
      }
      void add(osg::Node& n) {
        names.insert(n.getName());
        for (const std::string& d : n.getDescriptions()) descriptions.push_back(d);
      }
      std::set<std::string> names;
      std::vector<std::string> descriptions;
    } v;
    (*node)->accept(v);
    PlanEdit e;
    e.id = ed.id;
    e.kind = "patch";
    e.source = loc_text(ed.loc);
    e.model_file = pa.source;
    e.propagate = pa.propagate;
    std::set<std::string> listed;
    bool has_list = false, file_origin = false;
    for (const std::string& d : v.descriptions) {
      std::istringstream in(d);
      std::string word;
      in >> word;
      if (word == "origin") file_origin = bool(in >> e.position[0] >> e.position[1] >> e.position[2]);
      if (word == "tiles") {
        has_list = true;
        for (std::string t; in >> t;) listed.insert(t);
      }
    }
    if (pa.has_origin) e.position = pa.origin;
    if (!pa.has_origin && !file_origin) {
      diags.error(ed.loc, "patch '" + ed.id + "': " + pa.source_text + " does not state its origin (this format drops it); add origin = [x, y, z] as extract printed it");
      return false;
    }
    const TileGrid& g = ds.info.grid;
    std::set<TileKey> leaves;
    bool ok = true;
    for (const std::string& n : v.names) {
      auto k = TileKey::find_in(n, g.leaf_level);
      if (!k) {
        if (auto other = TileKey::parse(n); other && n.rfind("map_", 0) == 0) {
          diags.error(ed.loc, "patch '" + ed.id + "': group '" + n + "' is not a finest-level tile (level " + std::to_string(g.leaf_level) + ")");
          ok = false;
        }
        continue;
      }
      if (!view.exists(*k)) {
        diags.error(ed.loc, "patch '" + ed.id + "': group '" + n + "' names " + k->name() + ", a tile the dataset does not have");
        ok = false;
      } else {
        leaves.insert(*k);
      }
    }
    for (const std::string& t : listed)
      if (auto k = TileKey::parse(t); k && !leaves.count(*k)) {
        diags.error(ed.loc, "patch '" + ed.id + "': group '" + t + "' of the extract is missing from " + pa.source_text);
        ok = false;
      }
    if (!ok) return false;
    if (leaves.empty()) {
      diags.error(ed.loc, "patch '" + ed.id + "': " + pa.source_text + " holds no group named after a finest-level tile (map_" +
                              std::to_string(g.leaf_level) + "_X_Y)");
      return false;
    }
    (void)has_list;
    e.tiles_per_level.assign(size_t(g.leaf_level - ds.info.root_level + 1), {});
    for (const TileKey& k : leaves) {
      e.polygons.push_back(PlanPolygon{{{g.min_x(k), g.min_y(k)}, {g.max_x(k), g.min_y(k)}, {g.max_x(k), g.max_y(k)}, {g.min_x(k), g.max_y(k)}}, {}});
      for (TileKey t = k; t.level >= ds.info.root_level; t = t.parent()) {
        auto& lv = e.tiles_per_level[size_t(t.level - ds.info.root_level)];
        if (std::find(lv.begin(), lv.end(), t) == lv.end()) lv.push_back(t);
        if (t.level == 0) break;
      }
    }
    for (auto& lv : e.tiles_per_level) std::sort(lv.begin(), lv.end());
    influence(e);
    add(std::move(e), ed.loc, out);
    return true;
  }

  static std::vector<PlanPoint> convex_hull(std::vector<PlanPoint> p) {
    std::sort(p.begin(), p.end());
    p.erase(std::unique(p.begin(), p.end()), p.end());
    if (p.size() < 3) return p;
    std::vector<PlanPoint> h(2 * p.size());
    size_t k = 0;
    auto cross = [](const PlanPoint& o, const PlanPoint& a, const PlanPoint& b) {
      return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
    };
    for (size_t i = 0; i < p.size(); ++i) {
      while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
      h[k++] = p[i];
    }
    for (size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
      while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
      h[k++] = p[i - 1];
    }
    h.resize(k - 1);
    return h;  // counter-clockwise
  }

  // A convex counter-clockwise ring grown outwards by `d` (mitred corners).
  static std::vector<PlanPoint> grow_convex(const std::vector<PlanPoint>& r, double d) {
    if (d <= 0 || r.size() < 3) return r;
    std::vector<PlanPoint> o;
    const size_t n = r.size();
    for (size_t i = 0; i < n; ++i) {
      const PlanPoint& a = r[(i + n - 1) % n];
      const PlanPoint& b = r[i];
      const PlanPoint& c = r[(i + 1) % n];
      auto normal = [](const PlanPoint& u, const PlanPoint& v) {
        const double dx = v[0] - u[0], dy = v[1] - u[1], l = std::hypot(dx, dy);
        return PlanPoint{dy / l, -dx / l};  // outward for counter-clockwise rings
      };
      const PlanPoint n1 = normal(a, b), n2 = normal(b, c);
      const double k = d / std::max(0.2, 1 + n1[0] * n2[0] + n1[1] * n2[1]);
      o.push_back({b[0] + (n1[0] + n2[0]) * k, b[1] + (n1[1] + n2[1]) * k});
    }
    return o;
  }

  // Conflicting overlaps: two flattens to different heights on the same ground; a model on
  // ground that a later edit moves.
  void overlaps(const std::vector<PlanEdit>& edits) {
    auto boxes_overlap = [](const PlanEdit& a, const PlanEdit& b) {
      return a.bbox[0] < b.bbox[2] && b.bbox[0] < a.bbox[2] && a.bbox[1] < b.bbox[3] && b.bbox[1] < a.bbox[3];
    };
    for (size_t i = 0; i < edits.size(); ++i)
      for (size_t j = i + 1; j < edits.size(); ++j) {
        const PlanEdit& a = edits[i];
        const PlanEdit& b = edits[j];
        if (!boxes_overlap(a, b) || (locs[i].line == locs[j].line && locs[i].file == locs[j].file)) continue;
        const double cx = 0.5 * (std::max(a.bbox[0], b.bbox[0]) + std::min(a.bbox[2], b.bbox[2]));
        const double cy = 0.5 * (std::max(a.bbox[1], b.bbox[1]) + std::min(a.bbox[3], b.bbox[3]));
        if (a.kind == "flatten" && b.kind == "flatten") {
          const double za = a.plane_a * cx + a.plane_b * cy + a.plane_c, zb = b.plane_a * cx + b.plane_b * cy + b.plane_c;
          if (std::fabs(za - zb) > 0.01) {
            char msg[300];
            std::snprintf(msg, sizeof msg, "'%s' flattens ground that '%s' also flattens, to a different height (%.2f m vs %.2f m); the later one wins where they overlap",
                          b.id.c_str(), a.id.c_str(), zb, za);
            diags.warning(locs[j], msg);
            diags.note(locs[i], "'" + a.id + "' is here");
          }
        } else if (a.kind == "model" && b.kind != "model" && in_any(b, a.position[0], a.position[1], b.blend)) {
          diags.warning(locs[j], "'" + b.id + "' moves the ground under model '" + a.id + "', which was placed before it; give the model a higher 'order' to place it on the final ground");
          diags.note(locs[i], "'" + a.id + "' is here");
        }
      }
  }
  static bool in_any(const PlanEdit& e, double x, double y, double grow) {
    for (const PlanPolygon& p : e.polygons) {
      if (in_polygon({x, y}, p)) return true;
      for (size_t i = 0; i < p.outer.size(); ++i)
        if (seg_dist2({x, y}, p.outer[i], p.outer[(i + 1) % p.outer.size()]) <= grow * grow) return true;
    }
    return false;
  }
};

}  // namespace

std::optional<Plan> resolve(const Manifest& m, const std::string& dataset_dir, Diagnostics& diags) {
  auto ds = Dataset::open(dataset_dir);
  if (!ds.ok()) {
    diags.error(Loc{}, ds.status().message());
    return std::nullopt;
  }
  if (m.crs.empty()) {
    diags.error(Loc{}, m.path + ": the manifest has no 'crs'; it is needed to place the edits in the dataset");
    return std::nullopt;
  }
  Resolver r{m, *ds, diags, DatasetView(*ds), {}, {}, ds->info.grid.leaf_size / std::max(1, ds->info.grid_cells)};
  Plan plan;
  plan.dataset = dataset_dir;
  plan.info = ds->info;
  plan.manifest = m.path;
  plan.manifest_hash = m.canonical_sha256;  // content, not the file as spelled or commented
  bool ok = true;
  for (const Edit& e : m.edits) {
    if (!e.enabled) continue;
    ok = (e.kind == "model" ? r.model_edit(e, plan.edits) : e.kind == "patch" ? r.patch_edit(e, plan.edits) : r.height_edit(e, plan.edits)) && ok;
  }
  // A corrupt or missing file the edits needed: an error naming it, never a silent gap.
  for (const std::string& e : r.view.errors()) diags.error(Loc{}, e);
  if (!ok || !r.view.errors().empty()) return std::nullopt;
  r.overlaps(plan.edits);
  // Files and transforms.
  std::map<std::string, PlanFile> files;
  std::map<std::pair<std::string, TileKey>, size_t> tile_index;
  for (size_t i = 0; i < plan.edits.size(); ++i)
    for (const auto& level : plan.edits[i].tiles_per_level)
      for (const TileKey& k : level) {
        const TileKey fk = ds->info.file_key(k);
        const std::string path = ds->info.file_path(fk);
        PlanFile& f = files[path];
        f.key = fk;
        f.path = path;
        auto [it, fresh] = tile_index.emplace(std::make_pair(path, k), f.tiles.size());
        if (fresh) f.tiles.push_back(PlanTile{k, k.name(), {}, ""});
        f.tiles[it->second].edits.push_back(i);
      }
  for (auto& [path, f] : files) {
    std::sort(f.tiles.begin(), f.tiles.end(), [](const PlanTile& a, const PlanTile& b) { return a.key < b.key; });
    plan.files.push_back(std::move(f));
  }
  hash_plan(plan);
  return plan;
}

std::string plan_text(const Plan& p) {
  std::ostringstream o;
  auto f2 = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.2f", v);
    return std::string(b);
  };
  o << "plan for " << p.manifest << " on " << p.dataset << "\n";
  size_t total_tiles = 0;
  for (const PlanEdit& e : p.edits) {
    o << "\n" << e.kind << " '" << e.id << "'  (" << e.source << ")\n";
    if (e.kind == "flatten") {
      if (e.height_rule == "plane") {
        // Shown at the footprint's centre with its slopes: what a reviewer can check.
        const double cx = 0.5 * (e.bbox[0] + e.bbox[2]), cy = 0.5 * (e.bbox[1] + e.bbox[3]);
        o << "  target    plane through " << f2(e.plane_a * cx + e.plane_b * cy + e.plane_c) << " m at (" << f2(cx) << ", " << f2(cy)
          << "), rising " << f2(100 * e.plane_a) << " % east and " << f2(100 * e.plane_b) << " % north (from "
          << e.height_samples << " boundary samples)\n";
      }
      else if (e.height_rule == "value")
        o << "  target    " << f2(e.plane_c) << " m\n";
      else
        o << "  target    " << f2(e.plane_c) << " m from \"" << e.height_rule << "\" of " << e.height_samples << " finest-level samples\n";
      o << "  mode      " << e.mode << ", blend " << f2(e.blend) << " m, propagate " << e.propagate << "\n";
    } else if (e.kind == "offset") {
      o << "  dz        " << f2(e.dz) << " m, blend " << f2(e.blend) << " m, propagate " << e.propagate << "\n";
    } else if (e.kind == "patch") {
      o << "  patch     " << fs::path(e.model_file).filename().string() << ", origin " << f2(e.position[0]) << " " << f2(e.position[1]) << " "
        << f2(e.position[2]) << ", propagate " << e.propagate << "\n";
    } else {
      o << "  model     " << fs::path(e.model_file).filename().string() << " at " << f2(e.position[0]) << " " << f2(e.position[1])
        << " " << f2(e.position[2]) << (e.z_from_terrain ? " (z from terrain)" : "") << ", grid heading " << f2(e.grid_heading)
        << ", levels " << e.min_level << ".." << p.info.grid.leaf_level << "\n";
    }
    o << "  bbox      x " << f2(e.bbox[0]) << " .. " << f2(e.bbox[2]) << ", y " << f2(e.bbox[1]) << " .. " << f2(e.bbox[3]) << "\n";
    for (size_t i = e.tiles_per_level.size(); i-- > 0;) {
      const auto& ts = e.tiles_per_level[i];
      if (ts.empty()) continue;
      total_tiles += ts.size();
      o << "  level " << (p.info.root_level + int(i)) << "  " << ts.size() << " tile(s): ";
      for (size_t k = 0; k < ts.size() && k < 4; ++k) o << (k ? ", " : "") << ts[k].name();
      if (ts.size() > 4) o << ", ... (" << ts.size() - 4 << " more)";
      o << "\n";
    }
  }
  o << "\nfiles to rewrite (" << p.files.size() << "):\n";
  for (const PlanFile& f : p.files) {
    o << "  " << f.path << ":";
    for (size_t k = 0; k < f.tiles.size() && k < 5; ++k) o << " " << f.tiles[k].node;
    if (f.tiles.size() > 5) o << " ... (" << f.tiles.size() - 5 << " more)";
    o << "\n";
  }
  o << "\ntotal: " << p.edits.size() << " edit(s), " << total_tiles << " tile(s), " << p.files.size() << " file(s); plan "
    << p.hash.substr(0, 12) << "\n";
  return o.str();
}

}  // namespace r3dm
