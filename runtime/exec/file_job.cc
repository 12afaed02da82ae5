// One output file of a build: its transforms edited, models inserted, its descriptor and its
// PagedLOD's bounding sphere updated, written into staging (or kept as the source's bytes).
#include <algorithm>
#include <cfloat>
#include <cmath>
#include <osg/Geode>
#include <osg/Geometry>
#include <osg/PagedLOD>

#include "runtime/bounds.h"
#include "runtime/exec/executor_state.h"
#include "runtime/exec/link_check.h"
#include "runtime/safe_write.h"
#include "runtime/sha256.h"
#include "runtime/texture_atlas.h"

namespace r3dm::exec {

namespace fs = std::filesystem;

namespace {

// Descriptors print six decimals: boxes are compared at that precision.
bool same_box(const Box3& a, const Box3& b) {
  for (size_t k = 0; k < 3; ++k)
    if (std::fabs(a.min[k] - b.min[k]) > 1e-5 || std::fabs(a.max[k] - b.max[k]) > 1e-5)
      return false;
  return true;
}

// Widens an x, y extent (xmin ymin xmax ymax) by another.
void widen_xy(std::array<double, 4>& a, const std::array<double, 4>& b) {
  a = {std::min(a[0], b[0]), std::min(a[1], b[1]), std::max(a[2], b[2]), std::max(a[3], b[3])};
}

// The PagedLOD's bounding sphere follows the new geometry: the tile square, widened by anything
// (an inserted model's triangles) that reaches past it, over the new height range [zlo, zhi];
// its ranges follow that sphere. Its radius then grows, if need be, to hold the whole subtree
// `xy` (the finer levels a viewer pages in below it: a model's finer copies reach farther than
// this file's own boxes): OSG culls the node, children and all, by that sphere. (The ranges do
// not grow with it: when finer levels page in stays as for the tiles themselves.) Whether it
// grew so (the file must then be written even if nothing else in it changed).
bool update_sphere(osg::PagedLOD& plod, const TileGrid& g, const TileKey& key,
                   const TileDescriptor& desc, double zlo, double zhi,
                   const std::array<double, 4>& xy) {
  double x0 = g.min_x(key), y0 = g.min_y(key), x1 = g.max_x(key), y1 = g.max_y(key);
  auto widen = [&](const std::array<double, 3>& t, const Box3& b) {
    x0 = std::min(x0, t[0] + b.min[0]), x1 = std::max(x1, t[0] + b.max[0]);
    y0 = std::min(y0, t[1] + b.min[1]), y1 = std::max(y1, t[1] + b.max[1]);
  };
  widen(desc.translate, desc.bbox);
  for (const DescriptorLevel& c : desc.children) widen(c.translate, c.bbox);
  const double radius =
      0.5 * std::sqrt((x1 - x0) * (x1 - x0) + (y1 - y0) * (y1 - y0) + (zhi - zlo) * (zhi - zlo));
  const osg::Vec3d c = plod.getCenter();
  const bool square =
      x0 == g.min_x(key) && y0 == g.min_y(key) && x1 == g.max_x(key) && y1 == g.max_y(key);
  // (unwidened: keep synth's centre in x, y exactly)
  plod.setCenter(square ? osg::Vec3d(c.x(), c.y(), 0.5 * (zlo + zhi))
                        : osg::Vec3d(0.5 * (x0 + x1), 0.5 * (y0 + y1), 0.5 * (zlo + zhi)));
  const osg::Vec3d at = plod.getCenter();
  // The farthest corner of the subtree's box (this file's boxes and what its subtree reaches)
  // from the centre as stored: a float, up to 0.25 m from the box's middle at y ~ 6.6e6, so a
  // radius taken around the unrounded middle missed corners by as much.
  const double holds = std::max(
      radius,
      farthest_corner({at.x(), at.y(), at.z()}, {std::min(x0, xy[0]), std::min(y0, xy[1]), zlo,
                                                 std::max(x1, xy[2]), std::max(y1, xy[3]), zhi}));
  // (Grown only past a millimetre: a file no model widened keeps its sphere bit for bit, as
  // the float rounding of a centre on the box's middle moves a corner by micrometres.)
  const bool grows = holds > radius + 1e-3;
  plod.setRadius(grows ? float_at_least(holds) : float(radius));
  const float range = float(kLodRangeFactor * radius);
  for (unsigned i = 0; i < plod.getNumRanges(); ++i) {
    if (plod.getMaxRange(i) >= FLT_MAX)
      plod.setRange(i, range, FLT_MAX);
    else
      plod.setRange(i, 0.0f, range);
  }
  return grows;
}

}  // namespace

// Inserted models go into the tile's single Geode, one named Geometry per piece.
void Executor::insert_models(const PlanTile& t, osg::MatrixTransform& mt, const TileWork& w,
                             FileResult& r) {
  osg::Geode* geode = mt.getChild(0)->asGeode();
  const TileGrid& g = plan.info.grid;
  std::vector<osg::ref_ptr<osg::Geometry>> added;
  for (size_t e : t.edits) {
    auto m = models.find(e);
    if (m == models.end()) continue;
    auto lv = m->second.find(t.key.level);
    if (lv == m->second.end()) continue;  // coarser than min_level: bounds only
    for (auto& geom :
         pieces_in_tile(lv->second, t.key, g.min_x(t.key), g.min_y(t.key), g.max_x(t.key),
                        g.max_y(t.key), w.original.anchor, "r3dm-edit:" + plan.edits[e].id))
      added.push_back(geom);
  }
  pack_texture_atlas(added);
  if (!added.empty()) r.unchanged = false;
  for (auto& geom : added) {
    r.added += geom->getPrimitiveSet(0)->getNumIndices() / 3;
    geode->addDrawable(geom.get());
  }
}

// One transform: a leaf from phase 1, or a coarse tile edited here (directly, or by the
// propagated change of the finest level).
Status Executor::edit_transform(const PlanTile& t, osg::MatrixTransform& mt, FileResult& r,
                                const std::string& path) {
  TileWork local;
  const TileWork* w = nullptr;
  if (t.key.level == plan.info.grid.leaf_level) {
    w = &leaves.at(t.key);
  } else {
    auto mesh = read_tile_mesh(mt);
    if (!mesh.ok()) return Status::input_error(path + ": " + mesh.status().message());
    if (Status s = check_anchor(plan.info.grid, t.key, mesh->anchor, path); !s.ok()) return s;
    local = load_work(*mesh);
    w = &local;
    edit_coarse_tile(t, local);
    thin_flat(local, tile_box(t.key, 1e-9), thin_budget(t.key.level), false);
  }
  TileWork copy = *w;  // leaves are shared read-only between jobs
  if (!unchanged(copy)) r.unchanged = false;
  store(copy, mt);
  r.moved += copy.moved;
  r.added += copy.added_triangles;
  insert_models(t, mt, copy, r);
  r.tiles[t.key.level] += 1;
  const Box3 b = geometry_bounds(mt);  // terrain and inserted models
  r.boxes[t.key] = b;
  const TileGrid& g = plan.info.grid;
  const std::array<double, 3>& a = copy.original.anchor;
  widen_xy(r.xy, {g.min_x(t.key), g.min_y(t.key), g.max_x(t.key), g.max_y(t.key)});
  if (b.min[0] <= b.max[0])
    widen_xy(r.xy, {a[0] + b.min[0], a[1] + b.min[1], a[0] + b.max[0], a[1] + b.max[1]});
  r.zlo = std::min(r.zlo, copy.original.anchor[2] + b.min[2]);
  r.zhi = std::max(r.zhi, copy.original.anchor[2] + b.max[2]);
  return {};
}

// The descriptor: own box, children's boxes (leaves here, or rewritten child files); r's z range
// widened to the whole subtree. A file is kept as it was only if its descriptor did not change.
Result<TileDescriptor> Executor::update_descriptor(const PlanFile& f, FileResult& r) {
  auto desc = read_source_descriptor(plan.info.descriptor_path(f.key));
  if (!desc.ok()) return desc.status();
  r.sha_desc_in = inputs->at(f.path).descriptor;
  // The descriptor must describe this file: its name and anchor, its children's names and anchors.
  const std::string where = plan.info.descriptor_path(f.key);
  if (desc->name != f.key.name())
    return Status::input_error(where + ": names " + desc->name + ", not " + f.key.name() +
                               ": the descriptor is corrupt");
  if (Status s = check_anchor(plan.info.grid, f.key, desc->translate, where); !s.ok()) return s;
  for (const DescriptorLevel& c : desc->children) {
    auto k = TileKey::parse(c.name);
    if (!k || k->parent() != f.key)
      return Status::input_error(where + ": lists '" + c.name + "', not a child of " +
                                 f.key.name());
    if (Status s = check_anchor(plan.info.grid, *k, c.translate, where); !s.ok()) return s;
  }
  if (const std::string bad = descriptor_link_problem(*desc, plan.info, f.key); !bad.empty())
    return Status::input_error(where + ": " + bad);
  const TileDescriptor original = *desc;
  double zlo = desc->translate[2] + desc->bbox.min[2], zhi = desc->translate[2] + desc->bbox.max[2];
  if (auto b = r.boxes.find(f.key); b != r.boxes.end()) desc->bbox = b->second;
  auto box_xy = [](const std::array<double, 3>& t, const Box3& b) {
    return std::array<double, 4>{t[0] + b.min[0], t[1] + b.min[1], t[0] + b.max[0],
                                 t[1] + b.max[1]};
  };
  const TileGrid& g = plan.info.grid;
  widen_xy(r.xy, {g.min_x(f.key), g.min_y(f.key), g.max_x(f.key), g.max_y(f.key)});
  widen_xy(r.xy, box_xy(desc->translate, desc->bbox));
  zlo = std::min(zlo, desc->translate[2] + desc->bbox.min[2]);
  zhi = std::max(zhi, desc->translate[2] + desc->bbox.max[2]);
  for (DescriptorLevel& c : desc->children) {
    auto k = TileKey::parse(c.name);
    if (!k) continue;
    if (auto b = r.boxes.find(*k); b != r.boxes.end())
      c.bbox = b->second;
    else if (auto cb = child_boxes.find(*k); cb != child_boxes.end())
      c.bbox = cb->second;
    zlo = std::min(zlo, c.translate[2] + c.bbox.min[2]);
    zhi = std::max(zhi, c.translate[2] + c.bbox.max[2]);
    widen_xy(r.xy, box_xy(c.translate, c.bbox));
    if (auto cx = child_xy.find(*k); cx != child_xy.end()) widen_xy(r.xy, cx->second);
    if (auto cz = child_z.find(*k); cz != child_z.end())
      zlo = std::min(zlo, cz->second.first), zhi = std::max(zhi, cz->second.second);
  }
  r.zlo = zlo, r.zhi = zhi;
  if (!same_box(desc->bbox, original.bbox)) r.unchanged = false;
  for (size_t i = 0; i < desc->children.size(); ++i)
    if (!same_box(desc->children[i].bbox, original.children[i].bbox)) r.unchanged = false;
  return desc;
}

FileResult Executor::file_job(const PlanFile& f) {
  FileResult r;
  auto node = read_source_node(f.path);
  r.sha_in = inputs->at(f.path).source;
  if (!node.ok()) return r.status = node.status(), r;
  if (Status s = check_node_links(**node, plan.info, f.key, f.path); !s.ok())
    return r.status = s, r;
  auto ts = find_transforms(node->get());
  for (const PlanTile& t : f.tiles) {
    auto it = ts.find(t.node);
    if (it == ts.end())
      return r.status = Status::input_error(f.path + ": transform " + t.node +
                                            " not found (the plan does not match the dataset)"),
             r;
    if (Status s = edit_transform(t, *it->second, r, f.path); !s.ok()) return r.status = s, r;
  }
  auto desc = update_descriptor(f, r);
  if (!desc.ok()) return r.status = desc.status(), r;
  if (auto* plod = dynamic_cast<osg::PagedLOD*>(node->get()))
    if (update_sphere(*plod, plan.info.grid, f.key, *desc, r.zlo, r.zhi, r.xy)) r.unchanged = false;
  if (r.unchanged) return r;  // e.g. a patch that changed nothing: keep the source bytes
  const fs::path out = staging / f.path, dout = staging / plan.info.descriptor_path(f.key);
  std::error_code ec;
  fs::create_directories(out.parent_path(), ec);
  // write_node's two steps, so that the bytes written are hashed without reading them back.
  auto bytes = serialize_node(**node, plan.info.format);
  if (!bytes.ok())
    return r.status = Status::error(out.string() + ": " + bytes.status().message()), r;
  if (Status s = write_file_atomic(out, *bytes); !s.ok()) return r.status = s, r;
  if (Status s = write_descriptor(dout, *desc); !s.ok()) return r.status = s, r;
  r.sha_out = sha256_hex(*bytes);
  r.sha_desc_out = sha256_file(dout);
  return r;
}

}  // namespace r3dm::exec
