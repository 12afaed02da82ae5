// Resolving a model edit: its position and heading into the dataset's CRS, z from the terrain
// or the vertical datum, the placement matrix, its ground footprint, its levels, and the
// clear_footprint flatten that precedes it.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <osg/Matrixd>

#include "compiler/edits/model.h"
#include "compiler/model_outline.h"
#include "compiler/region.h"
#include "compiler/resolver.h"
#include "runtime/bounds.h"
#include "runtime/kernels/boundary_insert.h"
#include "runtime/model_io.h"

namespace r3dm {

namespace {

constexpr double kPi = 3.14159265358979323846;

void store_placement(const osg::Matrixd& M, ModelOp& op) {
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      op.placement[size_t(c * 4 + r)] = M(r, c);  // column-major, column-vector convention
}

// The eight corners of a model's bounding box, each times `M`.
std::array<osg::Vec3d, 8> corners(const Box3& b, const osg::Matrixd& M) {
  std::array<osg::Vec3d, 8> out;
  for (int c = 0; c < 8; ++c)
    out[size_t(c)] = osg::Vec3d(c & 1 ? b.max[0] : b.min[0], c & 2 ? b.max[1] : b.min[1],
                                c & 4 ? b.max[2] : b.min[2]) *
                     M;
  return out;
}

// Position (x, y, z) and grid heading in the dataset: x, y through PROJ, true north turned to
// grid north for geographic manifests, z from the terrain or the vertical datum, plus z_offset.
bool place(Resolver& r, const Edit& ed, const ModelEdit& mo, ModelOp& op) {
  const CrsTransform* t = r.horizontal(r.m.crs, ed.loc);
  if (!t) return false;
  std::vector<std::array<double, 3>> p{{mo.position[0], mo.position[1], 0}};
  std::string err;
  if (!t->apply(p, &err)) {
    r.diags.error(ed.loc, err);
    return false;
  }
  double heading = mo.heading;
  if (describe_crs(r.m.crs).geographic) {
    // True north to grid north: the grid bearing of a short step north at the position.
    std::vector<std::array<double, 3>> q{{mo.position[0], mo.position[1] + 1e-5, 0}};
    if (t->apply(q, &err)) heading += std::atan2(q[0][0] - p[0][0], q[0][1] - p[0][1]) * 180 / kPi;
  }
  op.grid_heading = heading;
  double z = mo.position[2];
  if (mo.z_terrain) {
    auto tz = r.view.terrain(p[0][0], p[0][1]);
    if (!tz) {
      r.diags.error(ed.loc, "model '" + ed.id +
                                "': no finest-level terrain under its position to clamp z = "
                                "\"terrain\" to");
      return false;
    }
    z = *tz;
    op.z_from_terrain = true;
  } else {
    auto az = r.absolute_height(mo.position[0], mo.position[1], mo.position[2], ed.loc);
    if (!az) return false;
    z = *az;
  }
  op.position = {p[0][0], p[0][1], z + mo.z_offset};
  return true;
}

// model -> dataset: translate * heading * pitch * roll * anchor * scale * up axis.
osg::Matrixd placement(const ModelEdit& mo, const ModelOp& op, const Box3& bounds) {
  osg::Matrixd up = mo.up_axis == UpAxis::kY ? osg::Matrixd::rotate(kPi / 2, osg::Vec3d(1, 0, 0))
                                             : osg::Matrixd::identity();
  osg::Matrixd scale = osg::Matrixd::scale(mo.scale[0], mo.scale[1], mo.scale[2]);
  osg::Matrixd pre = up * scale;  // OSG multiplies row vectors: v * up * scale
  Bounds3 b;
  for (const osg::Vec3d& v : corners(bounds, pre)) b.add(v.x(), v.y(), v.z());
  osg::Matrixd anchor = mo.anchor == Anchor::kBaseCenter
                            ? osg::Matrixd::translate(-0.5 * (b.min[0] + b.max[0]),
                                                      -0.5 * (b.min[1] + b.max[1]), -b.min[2])
                            : osg::Matrixd::identity();
  const double deg = kPi / 180;
  osg::Matrixd rot = osg::Matrixd::rotate(mo.roll * deg, osg::Vec3d(1, 0, 0)) *
                     osg::Matrixd::rotate(-mo.pitch * deg, osg::Vec3d(0, 1, 0)) *
                     osg::Matrixd::rotate((90.0 - op.grid_heading) * deg, osg::Vec3d(0, 0, 1));
  return pre * anchor * rot *
         osg::Matrixd::translate(op.position[0], op.position[1], op.position[2]);
}

// The flatten under the model, its own plan edit before it: the model's real outline (its
// triangles seen from above) grown by the margin. Its height meets the model's base: with an
// explicit z the ground is cleared to the base; with z = "terrain" the ground is cleared by the
// rule (default min) and the model's base is set on it (plus z_offset). A height given in
// clear_footprint is used as given.
bool clear_edit(Resolver& r, const Edit& ed, const ModelEdit& mo, osg::Node& model,
                const PlanEdit& e, ModelOp& op, osg::Matrixd& M, std::vector<PlanEdit>& out) {
  const ClearFootprint& cf = *mo.clear;
  const std::vector<ModelPiece> pieces = place_model_pieces(model, op.placement);
  double base = std::numeric_limits<double>::infinity();
  for (const ModelPiece& p : pieces)
    for (size_t v = 2; v < p.xyz.size(); v += 3) base = std::min(base, p.xyz[v]);
  PlanEdit c;
  c.id = ed.id + ":clear";
  c.source = e.source;
  c.polygons = model_outline(pieces, cf.margin);
  if (c.polygons.empty())  // nothing with an area from above (a sign seen edge-on): its box
    c.polygons = {PlanPolygon{grow_convex(e.polygons[0].outer, cf.margin), {}}};
  FlattenOp f;
  f.mode = cf.mode;
  f.blend = cf.blend;
  f.seats_model = true;
  Resolver::influence(c, boundary_reach(f.blend));
  if (!r.tiles(c, boundary_reach(f.blend), r.ds.info.root_level, ed.loc)) return false;
  if (!mo.z_terrain && !cf.height_given && std::isfinite(base)) {
    f.rule = HeightRule::kValue;
    f.c = base;  // already in the dataset's vertical CRS
  } else if (!r.target(c, f, cf.rule, cf.height, ed.loc)) {
    return false;
  }
  if (mo.z_terrain && std::isfinite(base)) {
    const double dzc = f.a * op.position[0] + f.b * op.position[1] + f.c + mo.z_offset - base;
    op.position[2] += dzc;
    M = M * osg::Matrixd::translate(0, 0, dzc);
    store_placement(M, op);
  }
  c.op = f;
  r.add(std::move(c), ed.loc, out);
  return true;
}

// Coarsest level: given, or where the model shrinks below about one texel.
int coarsest_level(const Resolver& r, const ModelEdit& mo, const PlanEdit& e, double height) {
  const DatasetInfo& info = r.ds.info;
  const double size = std::max({e.bbox[2] - e.bbox[0], e.bbox[3] - e.bbox[1], height});
  int coarsest = mo.min_level;
  if (coarsest < 0) {
    coarsest = info.grid.leaf_level;
    while (coarsest > info.root_level && size >= info.resolution(coarsest - 1)) --coarsest;
  }
  return std::max(coarsest, info.root_level);
}

}  // namespace

bool resolve_edit(Resolver& r, const Edit& ed, const ModelEdit& mo, std::vector<PlanEdit>& out) {
  PlanEdit e;
  e.id = ed.id;
  e.source = Resolver::loc_text(ed.loc);
  ModelOp op;
  op.file = mo.source;
  ModelReadOptions read = r.model_options();
  read.files_read = &op.side_files;
  auto node = read_model(mo.source, read);
  if (!node.ok()) {
    r.diags.error(ed.loc, node.status().message());
    return false;
  }
  auto bounds = model_bounds(**node);
  if (!bounds.ok()) {
    r.diags.error(ed.loc, mo.source_text + ": " + bounds.status().message());
    return false;
  }
  if (!place(r, ed, mo, op)) return false;
  osg::Matrixd M = placement(mo, op, *bounds);
  // The placed model must stay where tiles can hold it: a scale or a transform that overflows
  // (1e308 times a vertex) or leaves the projected range would give no tiles, or millions.
  for (const osg::Vec3d& v : corners(*bounds, M))
    for (double c : {v.x(), v.y(), v.z()})
      if (!std::isfinite(c) || std::fabs(c) > kMaxModelCoordinate) {
        char at[96];
        std::snprintf(at, sizeof at, "(%g, %g, %g)", v.x(), v.y(), v.z());
        r.diags.error(ed.loc, "model '" + ed.id + "': " + mo.source_text +
                                  " placed in the dataset reaches " + at +
                                  "; placed coordinates must be finite and within +-1e8 m (check "
                                  "its scale, position and units)");
        return false;
      }
  Bounds3 placed;
  for (const osg::Vec3d& v : corners(*bounds, M)) placed.add(v.x(), v.y(), v.z());
  if (placed.max_extent() > kMaxModelExtent) {
    char size[64];
    std::snprintf(size, sizeof size, "%.0f m", placed.max_extent());
    r.diags.error(ed.loc, "model '" + ed.id + "': " + mo.source_text + " placed spans " + size +
                              ", more than the 100 km a model may span (check its units and "
                              "scale)");
    return false;
  }
  store_placement(M, op);
  // Footprint: convex hull of the transformed bounding box corners.
  std::vector<PlanPoint> pts;
  Bounds3 world;
  for (const osg::Vec3d& v : corners(*bounds, M)) {
    pts.push_back({v.x(), v.y()});
    world.add(v.x(), v.y(), v.z());
  }
  e.polygons = {PlanPolygon{convex_hull(pts), {}}};
  Resolver::influence(e, 0);
  op.min_level = coarsest_level(r, mo, e, world.max[2] - world.min[2]);
  op.simplify_ratio = mo.simplify_ratio;
  op.simplify_error = mo.simplify_error;
  op.clear = mo.clear.has_value();
  if (mo.clear && !clear_edit(r, ed, mo, **node, e, op, M, out)) return false;
  // Tiles of every level: levels coarser than min_level get no geometry, but their bounds
  // (PagedLOD spheres, descriptor boxes) must still contain the model's finer copies.
  if (!r.tiles(e, 0, r.ds.info.root_level, ed.loc, "model")) return false;
  e.op = std::move(op);
  r.add(std::move(e), ed.loc, out);
  return true;
}

}  // namespace r3dm
