#include "compiler/resolver.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>

#include "compiler/coverage.h"
#include "compiler/footprint.h"
#include "compiler/region.h"
#include "runtime/bounds.h"
#include "runtime/crs_name.h"
#include "runtime/input_file.h"
#include "runtime/kernels/boundary_insert.h"

namespace r3dm {

namespace fs = std::filesystem;

Resolver::Resolver(const Manifest& manifest, const Dataset& dataset, Diagnostics& d)
    : m(manifest),
      ds(dataset),
      diags(d),
      view(dataset),
      sample_spacing(dataset.info.grid.leaf_size / std::max(1, dataset.info.grid_cells)) {}

std::string Resolver::loc_text(const Loc& l) {
  return (l.file ? l.file->path : std::string()) + ":" + std::to_string(l.line) + ":" +
         std::to_string(char_column(l));
}

ModelReadOptions Resolver::model_options() const {
  if (m.allow_outside_paths) return {};
  const fs::path dir = fs::path(m.path).parent_path();
  return {real_path(dir.empty() ? fs::path(".") : dir)};
}

std::string Resolver::dataset_crs() const { return compound_crs(ds.info.hcs, ds.info.vcs); }

const CrsTransform* Resolver::horizontal(const std::string& from, const Loc& at) {
  auto it = to_dataset.find(from);
  if (it == to_dataset.end()) {
    std::string err;
    it = to_dataset.emplace(from, CrsTransform::create(from, ds.info.hcs, &err)).first;
    if (!it->second) diags.error(at, err);
  }
  return it->second.get();
}

bool Resolver::transform_polygons(const Footprint& fp, std::vector<PlanPolygon>& out,
                                  const Loc& at) {
  const CrsTransform* t = horizontal(fp.crs.empty() ? m.crs : fp.crs, at);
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
    return true;
  };
  for (const Polygon& p : fp.polygons) {
    PlanPolygon q;
    if (!ring(p.outer, q.outer)) return false;
    // A transformation may mirror (rare axis conventions): keep the orientation contract.
    if (signed_area(q.outer) < 0) std::reverse(q.outer.begin(), q.outer.end());
    for (const Ring& h : p.holes) {
      q.holes.emplace_back();
      if (!ring(h, q.holes.back())) return false;
      if (signed_area(q.holes.back()) > 0)
        std::reverse(q.holes.back().begin(), q.holes.back().end());
    }
    out.push_back(std::move(q));
  }
  return true;
}

void Resolver::influence(PlanEdit& e, double reach) {
  Bounds2 b;
  for (const PlanPolygon& p : e.polygons) b.add_all(p.outer);
  e.bbox = b.box(reach);
}

// "; with x and y swapped ..." when the points would fall inside the dataset swapped.
std::string Resolver::outside_hint(const GroundPoints& g) {
  const auto it = to_dataset.find(g.crs.empty() ? m.crs : g.crs);
  if (it == to_dataset.end() || !it->second) return "";
  std::vector<std::array<double, 3>> pts;
  for (const Point2& q : g.points) pts.push_back({q[0], q[1], 0});
  if (std::string h = swapped_axes_hint(pts, *it->second, ds.info.extent); !h.empty()) return h;
  // Coordinates in the dataset's CRS under another name (a manifest copied from another city):
  // as they are, they would lie inside.
  const std::string& crs = g.crs.empty() ? m.crs : g.crs;
  const Box3& x = ds.info.extent;
  const bool as_is = !pts.empty() && std::all_of(pts.begin(), pts.end(), [&](const auto& p) {
    return p[0] >= x.min[0] && p[0] <= x.max[0] && p[1] >= x.min[1] && p[1] <= x.max[1];
  });
  return as_is ? "; read in the dataset's own CRS (" + crs_display_name(ds.info.hcs) +
                     ") instead of " + crs + ", the coordinates would lie inside: is the crs right?"
               : "";
}

namespace {

// The tile keys of one level that the edit's box [bbox] spans, as key_at gives them.
struct KeyRange {
  int64_t x0, y0, x1, y1;
  bool holds(const TileKey& k) const { return k.x >= x0 && k.x <= x1 && k.y >= y0 && k.y <= y1; }
};

// Whether a segment meets the closed box [x0,x1]x[y0,y1] (Liang-Barsky clipping).
bool segment_meets_box(const PlanPoint& a, const PlanPoint& b, double x0, double y0, double x1,
                       double y1) {
  double t0 = 0, t1 = 1;
  const double d[2] = {b[0] - a[0], b[1] - a[1]};
  const double lo[2] = {x0, y0}, hi[2] = {x1, y1};
  for (int c = 0; c < 2; ++c) {
    if (d[c] == 0) {
      if (a[size_t(c)] < lo[c] || a[size_t(c)] > hi[c]) return false;
      continue;
    }
    double ta = (lo[c] - a[size_t(c)]) / d[c], tb = (hi[c] - a[size_t(c)]) / d[c];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta), t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

// Whether the square lies wholly inside the polygons, clear of every ring (grown a little: in
// doubt, no), so that every smaller square in it touches them.
bool square_inside(const std::vector<PlanPolygon>& polys, double x0, double y0, double x1,
                   double y1) {
  const double m = 1e-6 * (x1 - x0) + 1e-6;
  auto clear = [&](const std::vector<PlanPoint>& r) {
    for (size_t i = 0; i < r.size(); ++i)
      if (segment_meets_box(r[i], r[(i + 1) % r.size()], x0 - m, y0 - m, x1 + m, y1 + m))
        return false;
    return true;
  };
  bool in = false;
  for (const PlanPolygon& p : polys) {
    if (!clear(p.outer)) return false;
    for (const auto& h : p.holes)
      if (!clear(h)) return false;
    in = in || in_polygon({0.5 * (x0 + x1), 0.5 * (y0 + y1)}, p);
  }
  return in;
}

// A square grown by a hair: the walks descend through it, so that a child whose rounded bounds
// stick out of its parent's by an ulp is still reached; what is kept uses the exact test.
bool near_square(const std::vector<PlanPolygon>& polys, double x0, double y0, double x1, double y1,
                 double reach) {
  return square_touches(polys, x0, y0, x1, y1, reach + 1e-9 * (x1 - x0) + 1e-9);
}

// Finest-level tiles in `leaf` (the box's keys) that the footprint itself touches, existing or
// not (what "partly outside" counts); nullopt when counting them would take more than a budget
// of squares (a footprint of a continent: the count is then not given). A quadtree walk from a
// level where the box is at most 2 x 2 tiles: squares clear of the footprint are skipped, squares
// wholly inside it counted at once, so the cost follows the outline, not the area.
std::optional<size_t> finest_under_footprint(const TileGrid& g,
                                             const std::vector<PlanPolygon>& polys,
                                             const KeyRange& leaf) {
  int top = g.leaf_level;
  while (top > 0 && ((leaf.x1 >> (g.leaf_level - top)) - (leaf.x0 >> (g.leaf_level - top)) > 1 ||
                     (leaf.y1 >> (g.leaf_level - top)) - (leaf.y0 >> (g.leaf_level - top)) > 1))
    --top;
  size_t count = 0, budget = size_t(1) << 20;
  std::vector<TileKey> stack;
  const int d0 = g.leaf_level - top;
  for (int64_t y = leaf.y0 >> d0; y <= leaf.y1 >> d0; ++y)
    for (int64_t x = leaf.x0 >> d0; x <= leaf.x1 >> d0; ++x) stack.push_back({top, x, y});
  while (!stack.empty()) {
    if (budget-- == 0) return std::nullopt;
    const TileKey k = stack.back();
    stack.pop_back();
    const int d = g.leaf_level - k.level;
    // Its finest tiles: [k.x << d, ((k.x + 1) << d) - 1], likewise y.
    const int64_t fx0 = k.x * (int64_t(1) << d), fx1 = (k.x + 1) * (int64_t(1) << d) - 1;
    const int64_t fy0 = k.y * (int64_t(1) << d), fy1 = (k.y + 1) * (int64_t(1) << d) - 1;
    if (fx1 < leaf.x0 || fx0 > leaf.x1 || fy1 < leaf.y0 || fy0 > leaf.y1) continue;
    const double x0 = g.min_x(k), y0 = g.min_y(k), x1 = g.max_x(k), y1 = g.max_y(k);
    if (d == 0) {
      count += square_touches(polys, x0, y0, x1, y1, 0);
      continue;
    }
    if (!near_square(polys, x0, y0, x1, y1, 0)) continue;
    if (fx0 >= leaf.x0 && fx1 <= leaf.x1 && fy0 >= leaf.y0 && fy1 <= leaf.y1 && d < 31 &&
        square_inside(polys, x0, y0, x1, y1)) {
      count += size_t(1) << (2 * d);
      continue;
    }
    for (int c = 0; c < 4; ++c)
      stack.push_back({k.level + 1, 2 * k.x + (c & 1), 2 * k.y + (c >> 1)});
  }
  return count;
}

}  // namespace

bool Resolver::tiles(PlanEdit& e, double reach, int coarsest, const Loc& at, const char* what,
                     const GroundPoints* hint) {
  const TileGrid& g = ds.info.grid;
  const int root = ds.info.root_level, top = std::max(coarsest, root);
  e.tiles_per_level.assign(size_t(g.leaf_level - root + 1), {});
  std::vector<KeyRange> range;  // per level from the root level
  for (int L = root; L <= g.leaf_level; ++L) {
    const TileKey a = g.key_at(L, e.bbox[0], e.bbox[1]), b = g.key_at(L, e.bbox[2], e.bbox[3]);
    range.push_back({a.x, a.y, b.x, b.y});
  }
  auto touches = [&](const TileKey& k, double r) {
    return square_touches(e.polygons, g.min_x(k), g.min_y(k), g.max_x(k), g.max_y(k), r);
  };
  auto wanted = [&](const TileKey& k) {
    return range[size_t(k.level - root)].holds(k) &&
           near_square(e.polygons, g.min_x(k), g.min_y(k), g.max_x(k), g.max_y(k), reach);
  };
  // A tile exists only under an existing parent (dataset.xml lists the roots, each file its
  // children) and touches only inside a square that touches: walking down from the roots finds
  // every tile of the box's walk over all its keys, at a cost that follows the tiles that exist,
  // not the area the box covers (a 2000 km footprint took minutes).
  size_t existing_leaf = 0;
  std::vector<TileKey> stack;
  for (const TileKey& r : ds.info.roots)
    if (wanted(r)) stack.push_back(r);
  while (!stack.empty()) {
    const TileKey k = stack.back();
    stack.pop_back();
    if (!view.exists(k)) continue;
    const bool kept = touches(k, reach);
    if (kept && k.level >= top) e.tiles_per_level[size_t(k.level - root)].push_back(k);
    if (k.level == g.leaf_level) {
      // Only the footprint itself counts for "outside"; a blend band may hang over the edge.
      existing_leaf += kept && touches(k, 0);
      continue;
    }
    for (int c = 0; c < 4; ++c) {
      const TileKey child{k.level + 1, 2 * k.x + (c & 1), 2 * k.y + (c >> 1)};
      if (wanted(child)) stack.push_back(child);
    }
  }
  // Row by row, west to east, as plans list them.
  for (auto& level : e.tiles_per_level)
    std::sort(level.begin(), level.end(), [](const TileKey& a, const TileKey& b) {
      return a.y != b.y ? a.y < b.y : a.x < b.x;
    });
  const std::string name = std::string(what) + " '" + e.id + "'";
  if (existing_leaf == 0) {
    char ext[160];
    std::snprintf(ext, sizeof ext, "x %.2f..%.2f, y %.2f..%.2f", ds.info.extent.min[0],
                  ds.info.extent.max[0], ds.info.extent.min[1], ds.info.extent.max[1]);
    // (Inside the extent, the tiles are missing there: a gap, nodata, an area left out.)
    const Box3& x = ds.info.extent;
    const bool in_extent = e.bbox[2] >= x.min[0] && e.bbox[0] <= x.max[0] &&
                           e.bbox[3] >= x.min[1] && e.bbox[1] <= x.max[1];
    diags.error(
        at, name +
                (in_extent ? " lies where the dataset has no finest-level tile: inside "
                             "its extent (" +
                                 std::string(ext) + " in " + crs_display_name(ds.info.hcs) +
                                 "), but in a gap of its tiles (no data there)"
                           : " lies wholly outside the dataset (no finest-level tile "
                             "under it; the dataset covers " +
                                 std::string(ext) + " in " + crs_display_name(ds.info.hcs) + ")") +
                (hint ? outside_hint(*hint) : ""));
    return false;
  }
  const KeyRange& leaf = range.back();
  const std::optional<size_t> candidates_leaf = finest_under_footprint(g, e.polygons, leaf);
  if (!candidates_leaf)
    diags.warning(at, name + " lies partly outside the dataset: only " +
                          std::to_string(existing_leaf) +
                          " finest-level tiles under it exist, of too many to count");
  else if (existing_leaf < *candidates_leaf)
    diags.warning(at, name + " lies partly outside the dataset: " +
                          std::to_string(*candidates_leaf - existing_leaf) + " of its " +
                          std::to_string(*candidates_leaf) + " finest-level tiles do not exist");
  return true;
}

bool Resolver::footprint_edit(const Edit& ed, const Footprint& fp, double blend, PlanEdit& e) {
  const double reach = boundary_reach(blend);
  e.id = ed.id;
  e.source = loc_text(ed.loc);
  if (!transform_polygons(fp, e.polygons, ed.loc) || e.polygons.empty()) return false;
  influence(e, reach);
  const GroundPoints where = footprint_ground(fp);
  return tiles(e, reach, ds.info.root_level, ed.loc, "edit", &where);
}

void Resolver::add(PlanEdit e, const Loc& at, std::vector<PlanEdit>& out) {
  out.push_back(std::move(e));
  locs.push_back(at);
}

namespace {

bool boxes_overlap(const PlanEdit& a, const PlanEdit& b) {
  return a.bbox[0] < b.bbox[2] && b.bbox[0] < a.bbox[2] && a.bbox[1] < b.bbox[3] &&
         b.bbox[1] < a.bbox[3];
}

// Every pair (i < j) of edits whose boxes overlap, in (i, j) order: a sweep over the boxes' west
// edges instead of all pairs (100 000 edits over a country took minutes as all pairs).
std::vector<std::pair<size_t, size_t>> overlapping_pairs(const std::vector<PlanEdit>& edits) {
  std::vector<size_t> west(edits.size());
  for (size_t i = 0; i < west.size(); ++i) west[i] = i;
  std::stable_sort(west.begin(), west.end(),
                   [&](size_t a, size_t b) { return edits[a].bbox[0] < edits[b].bbox[0]; });
  std::vector<std::pair<size_t, size_t>> pairs;
  for (size_t p = 0; p < west.size(); ++p)
    // Sorted by west edge: once a box starts at or east of p's east edge, so do all after it.
    for (size_t q = p + 1; q < west.size() && edits[west[q]].bbox[0] < edits[west[p]].bbox[2]; ++q)
      if (boxes_overlap(edits[west[p]], edits[west[q]]))
        pairs.push_back(std::minmax(west[p], west[q]));
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

// Whether (x, y) is inside the edit's polygons or within `grow` of their outer rings.
bool in_any(const PlanEdit& e, double x, double y, double grow) {
  for (const PlanPolygon& p : e.polygons) {
    if (in_polygon({x, y}, p)) return true;
    for (size_t i = 0; i < p.outer.size(); ++i)
      if (seg_dist2({x, y}, p.outer[i], p.outer[(i + 1) % p.outer.size()]) <= grow * grow)
        return true;
  }
  return false;
}

// Whether p lies inside the edit's polygons and farther than 1 mm from every ring.
bool strictly_in(const PlanEdit& e, const P2& p) {
  auto near_ring = [&](const std::vector<P2>& r) {
    for (size_t i = 0; i < r.size(); ++i)
      if (seg_dist2(p, r[i], r[(i + 1) % r.size()]) <= 1e-6) return true;
    return false;
  };
  for (const PlanPolygon& q : e.polygons) {
    if (!in_polygon(p, q) || near_ring(q.outer)) continue;
    if (std::none_of(q.holes.begin(), q.holes.end(), near_ring)) return true;
  }
  return false;
}

// Whether the footprints of a and b share area, not only an edge or a corner (touching
// footprints, as a city's are, overlap nowhere): a point of one's outline or just inside each
// of its edges lies inside the other, or two edges cross.
bool footprints_overlap(const PlanEdit& a, const PlanEdit& b) {
  // Every ring, holes too (they run clockwise: the region is on each ring's left).
  auto rings = [](const PlanEdit& e) {
    std::vector<const std::vector<P2>*> r;
    for (const PlanPolygon& p : e.polygons) {
      r.push_back(&p.outer);
      for (const auto& h : p.holes) r.push_back(&h);
    }
    return r;
  };
  auto probe = [&](const PlanEdit& from, const PlanEdit& into) {
    for (const std::vector<P2>* r : rings(from))
      for (size_t i = 0; i < r->size(); ++i) {
        const P2 u = (*r)[i], v = (*r)[(i + 1) % r->size()];
        const double dx = v[0] - u[0], dy = v[1] - u[1], l = std::hypot(dx, dy);
        if (!(l > 0)) continue;
        // 2 mm to 1 cm in: beyond strictly_in's 1 mm from the other's rings.
        const double in = std::max(2e-3, std::min(0.01, 1e-3 * l)) / l;
        const P2 mid{0.5 * (u[0] + v[0]) - in * dy, 0.5 * (u[1] + v[1]) + in * dx};
        if (strictly_in(into, u) || strictly_in(into, mid)) return true;
      }
    return false;
  };
  if (probe(a, b) || probe(b, a)) return true;
  for (const std::vector<P2>* p : rings(a))
    for (const std::vector<P2>* q : rings(b))
      for (size_t i = 0; i < p->size(); ++i)
        for (size_t j = 0; j < q->size(); ++j) {
          const P2 &u = (*p)[i], &v = (*p)[(i + 1) % p->size()];
          const P2 &s = (*q)[j], &t = (*q)[(j + 1) % q->size()];
          const double o1 = orient2(u, v, s), o2 = orient2(u, v, t), o3 = orient2(s, t, u),
                       o4 = orient2(s, t, v);
          if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) &&
              ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0)))
            return true;
        }
  return false;
}

template <class F>
auto on_op(const PlanEdit& e, F f) {
  return std::visit(f, e.op);
}

}  // namespace

void Resolver::overlaps(const std::vector<PlanEdit>& edits) {
  for (const auto& [i, j] : overlapping_pairs(edits)) {
    const PlanEdit& a = edits[i];
    const PlanEdit& b = edits[j];
    if (locs[i].line == locs[j].line && locs[i].file == locs[j].file) continue;
    const double cx = 0.5 * (std::max(a.bbox[0], b.bbox[0]) + std::min(a.bbox[2], b.bbox[2]));
    const double cy = 0.5 * (std::max(a.bbox[1], b.bbox[1]) + std::min(a.bbox[3], b.bbox[3]));
    const auto za = on_op(a, [&](const auto& op) { return ops::target_height(op, cx, cy); });
    const auto zb = on_op(b, [&](const auto& op) { return ops::target_height(op, cx, cy); });
    const auto stands = on_op(a, [](const auto& op) { return ops::stands_at(op); });
    const bool b_stands = on_op(b, [](const auto& op) { return ops::stands_at(op); }).has_value();
    if (za && zb) {
      if (std::fabs(*za - *zb) <= 0.01 || !footprints_overlap(a, b)) continue;
      char msg[300];
      std::snprintf(msg, sizeof msg,
                    "'%s' flattens ground that '%s' also flattens, to a different height "
                    "(%.2f m vs %.2f m); the later one wins where they overlap",
                    b.id.c_str(), a.id.c_str(), *zb, *za);
      diags.warning(locs[j], msg);
      diags.note(locs[i], "'" + a.id + "' is here");
    } else if (stands && !b_stands &&
               in_any(b, (*stands)[0], (*stands)[1],
                      on_op(b, [](const auto& op) { return ops::reach(op); }))) {
      diags.warning(locs[j], "'" + b.id + "' moves the ground under model '" + a.id +
                                 "', which was placed before it; give the model a higher "
                                 "'order' to place it on the final ground");
      diags.note(locs[i], "'" + a.id + "' is here");
    }
  }
}

}  // namespace r3dm
