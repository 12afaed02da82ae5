#include "runtime/inspect.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <deque>
#include <osg/Geometry>
#include <osg/PagedLOD>
#include <set>
#include <sstream>

#include "runtime/crs_name.h"
#include "runtime/exec/link_check.h"
#include "runtime/fsutil.h"
#include "runtime/json.h"
#include "runtime/pager_check.h"
#include "runtime/tile_io.h"

namespace r3dm {

namespace fs = std::filesystem;

namespace {

constexpr double kBoxTolerance = 0.01;    // descriptor vs geometry, metres
constexpr double kCrackTolerance = 1e-3;  // shared border vertices, metres

struct BorderPoint {
  double t, z;  // position along the border, height (world)
  bool operator<(const BorderPoint& o) const { return t != o.t ? t < o.t : z < o.z; }
};
// Vertices on the four sides of one tile, world coordinates: 0 west, 1 east, 2 south, 3 north.
using Borders = std::array<std::vector<BorderPoint>, 4>;

Borders borders_of(const TileMesh& m, double s) {
  Borders b;
  const double h = 0.5 * s, eps = 1e-6 * s;
  for (size_t v = 0; v < m.vertex_count(); ++v) {
    const double x = m.xyz[3 * v], y = m.xyz[3 * v + 1], z = m.anchor[2] + m.xyz[3 * v + 2];
    const double wx = m.anchor[0] + x, wy = m.anchor[1] + y;
    if (std::fabs(x + h) < eps) b[0].push_back({wy, z});
    if (std::fabs(x - h) < eps) b[1].push_back({wy, z});
    if (std::fabs(y + h) < eps) b[2].push_back({wx, z});
    if (std::fabs(y - h) < eps) b[3].push_back({wx, z});
  }
  for (auto& side : b) std::sort(side.begin(), side.end());
  return b;
}

bool box_close(const Box3& a, const Box3& b) {
  for (int k = 0; k < 3; ++k)
    if (std::fabs(a.min[k] - b.min[k]) > kBoxTolerance ||
        std::fabs(a.max[k] - b.max[k]) > kBoxTolerance)
      return false;
  return true;
}

std::string box_text(const Box3& b) {
  std::ostringstream o;
  o << format_fixed(b.min[0], 3) << " " << format_fixed(b.max[0], 3) << " "
    << format_fixed(b.min[1], 3) << " " << format_fixed(b.max[1], 3) << " "
    << format_fixed(b.min[2], 3) << " " << format_fixed(b.max[2], 3);
  return o.str();
}

struct Walker {
  const Dataset& ds;
  bool check;
  InspectReport& rep;
  std::map<TileKey, Borders> borders;
  std::set<TileKey> seen_tiles;

  void problem(const std::string& file, const std::string& node, const std::string& msg) {
    rep.problems.push_back({file, node, msg});
  }

  // One transform: stats, structure, descriptor agreement, border vertices.
  void transform(osg::MatrixTransform& t, const std::string& file, const TileKey& expect,
                 const DescriptorLevel* entry) {
    const MeshCounts mc = count_meshes(&t);
    InspectLevel& lv = rep.levels[expect.level];
    lv.tiles += 1;
    lv.vertices += mc.vertices;
    lv.triangles += mc.triangles;
    lv.geometries += mc.geometries;
    seen_tiles.insert(expect);
    if (!check) return;
    auto mesh = read_tile_mesh(t);
    if (!mesh.ok()) {
      problem(file, t.getName(), mesh.status().message());
      return;
    }
    if (entry) {
      const osg::Vec3d a = t.getMatrix().getTrans();
      if (std::fabs(a.x() - entry->translate[0]) > kBoxTolerance ||
          std::fabs(a.y() - entry->translate[1]) > kBoxTolerance ||
          std::fabs(a.z() - entry->translate[2]) > kBoxTolerance)
        problem(file, t.getName(), "descriptor translate differs from the transform's translation");
      const Box3 geom = geometry_bounds(t);
      if (!box_close(geom, entry->bbox))
        problem(file, t.getName(),
                "descriptor bbox " + box_text(entry->bbox) + " differs from the geometry's " +
                    box_text(geom));
    }
    borders[expect] = borders_of(*mesh, ds.info.grid.tile_size(expect.level));
  }

  void file(const TileKey& k, const DescriptorLevel* parent_entry,
            std::deque<std::pair<TileKey, DescriptorLevel>>& queue) {
    const std::string rel = ds.info.file_path(k), drel = ds.info.descriptor_path(k);
    auto desc = read_descriptor(ds.descriptor(k));
    if (!desc.ok()) {
      problem(drel, "", desc.status().message());
      return;
    }
    auto node = read_node(ds.file(k));
    if (!node.ok()) {
      problem(rel, "", node.status().message());
      return;
    }
    rep.levels[k.level].files += 1;
    osg::PagedLOD* plod = dynamic_cast<osg::PagedLOD*>(node->get());
    if (!plod) {
      problem(rel, "", "root node is not an osg::PagedLOD");
      return;
    }
    const bool leaves_here = k.level == ds.info.grid.leaf_level - 1;
    std::map<std::string, const DescriptorLevel*> entries;
    for (const DescriptorLevel& e : desc->children) entries[e.name] = &e;
    if (check && desc->name != k.name())
      problem(drel, "", "descriptor <name> is '" + desc->name + "', expected " + k.name());
    // (A descriptor's links are what tools other than a viewer follow: the layout's, as a
    // PagedLOD's below.)
    if (const std::string bad = exec::descriptor_link_problem(*desc, ds.info, k);
        check && !bad.empty())
      problem(drel, "", bad);
    // The file's own transform, then every other transform in it.
    DescriptorLevel own_entry;
    own_entry.translate = desc->translate;
    own_entry.bbox = desc->bbox;
    if (check && parent_entry && !box_close(parent_entry->bbox, desc->bbox))
      problem(drel, k.name(),
              "bbox " + box_text(desc->bbox) + " differs from the parent descriptor's " +
                  box_text(parent_entry->bbox));
    bool own_found = false;
    std::set<std::string> names;
    for (osg::MatrixTransform* t : find_transforms_all(plod)) {
      const std::string& name = t->getName();
      if (!names.insert(name).second) {
        if (check) problem(rel, name, "two transforms with the same name in one file");
        continue;
      }
      auto tk = TileKey::parse(name);
      if (!tk) {
        if (check) problem(rel, name, "transform name is not map_L_X_Y");
        continue;
      }
      if (*tk == k) {
        own_found = true;
        if (check && (plod->getNumChildren() == 0 || plod->getChild(0) != t))
          problem(rel, name, "the tile's own transform must be child 0 of the PagedLOD");
        transform(*t, rel, k, check ? &own_entry : nullptr);
      } else if (leaves_here && tk->level == ds.info.grid.leaf_level && tk->parent() == k) {
        auto e = entries.find(name);
        if (check && e == entries.end())
          problem(drel, name, "leaf transform has no <lod><level> entry in the descriptor");
        transform(*t, rel, *tk, e == entries.end() ? nullptr : e->second);
        entries.erase(name);
      } else if (check) {
        problem(rel, name,
                "transform belongs in " + ds.info.file_path(ds.info.file_key(*tk)) +
                    ", not in this file");
      }
    }
    if (check && !own_found)
      problem(rel, k.name(), "file lacks the tile's own transform " + k.name());
    // Child files linked by the PagedLOD.
    for (unsigned i = 0; i < plod->getNumFileNames(); ++i) {
      const std::string& f = plod->getFileName(i);
      if (f.empty()) continue;
      const fs::path target = (ds.file(k).parent_path() / f).lexically_normal();
      auto ck = TileKey::parse(f);
      if (!ck || ck->level != k.level + 1 || ck->parent() != k) {
        if (check) problem(rel, "", "PagedLOD link '" + f + "' is not a child tile of " + k.name());
        continue;
      }
      std::error_code ec;
      if (!fs::is_regular_file(target, ec)) {
        if (check) problem(rel, "", "PagedLOD link '" + f + "' does not resolve");
        continue;
      }
      if (check && target != ds.file(*ck).lexically_normal())
        problem(rel, "",
                "PagedLOD link '" + f + "' is not at the layout's path " + ds.info.file_path(*ck));
      auto e = entries.find(ck->name());
      if (e == entries.end()) {
        if (check)
          problem(drel, ck->name(), "child file has no <lod><level> entry in the descriptor");
        queue.push_back({*ck, DescriptorLevel{}});  // no entry to compare against
      } else {
        queue.push_back({*ck, *e->second});
        entries.erase(e);
      }
    }
    if (check)
      for (const auto& [name, e] : entries)
        problem(drel, name, "descriptor lists a child that the file does not hold or link");
  }

  void cracks() {
    for (const auto& [k, b] : borders) {
      const TileKey east{k.level, k.x + 1, k.y}, north{k.level, k.x, k.y + 1};
      compare(k, b[1], east, 0);
      compare(k, b[3], north, 2);
    }
  }
  void compare(const TileKey& a, const std::vector<BorderPoint>& pa, const TileKey& bk, int side) {
    auto it = borders.find(bk);
    if (it == borders.end()) return;
    const std::vector<BorderPoint>& pb = it->second[side];
    const std::string file = ds.info.file_path(ds.info.file_key(a));
    size_t i = 0, j = 0;
    while (i < pa.size() || j < pb.size()) {
      if (i < pa.size() && j < pb.size() && std::fabs(pa[i].t - pb[j].t) <= kCrackTolerance) {
        if (std::fabs(pa[i].z - pb[j].z) > kCrackTolerance) {
          problem(file, a.name(),
                  "crack with " + bk.name() + ": shared border vertex at " +
                      format_fixed(pa[i].t, 3) + " has z " + format_fixed(pa[i].z, 3) + " vs " +
                      format_fixed(pb[j].z, 3));
          return;
        }
        ++i, ++j;
      } else {
        const bool only_a = j >= pb.size() || (i < pa.size() && pa[i].t < pb[j].t);
        const double t = only_a ? pa[i].t : pb[j].t;
        problem(file, a.name(),
                "crack with " + bk.name() + ": border vertex at " + format_fixed(t, 3) +
                    " exists only in " + (only_a ? a.name() : bk.name()));
        return;
      }
    }
  }
};

// The dataset as a viewer pages it (pager_check.h): links that leave the dataset, depend on the
// working folder or do not load, and tiles the pager never reaches.
void pager_problems(const fs::path& dir, const std::set<TileKey>& tiles, InspectReport& rep) {
  auto pr = page_like_a_viewer(dir);
  if (!pr.ok()) {
    rep.problems.push_back({"", "", "paging like a viewer failed: " + pr.status().message()});
    return;
  }
  for (const std::string& f : pr->opened_outside)
    rep.problems.push_back(
        {"", "", "a viewer paging this dataset opens " + f + ", outside the dataset"});
  for (const std::string& p : pr->problems)
    rep.problems.push_back({"", "", "paging like a viewer: " + p});
  if (!pr->opened_outside.empty() || !pr->problems.empty()) return;
  for (const TileKey& k : tiles)
    if (!pr->transforms.count(k.name()))
      rep.problems.push_back({"", k.name(), "not reached by a viewer paging from the roots"});
}

}  // namespace

Result<InspectReport> inspect(const fs::path& dir, bool check, const ProgressFn& progress) {
  auto ds = Dataset::open(dir);
  if (!ds.ok()) return ds.status();
  InspectReport rep;
  rep.info = ds->info;
  rep.bytes = tree_size(dir);
  Walker w{*ds, check, rep, {}, {}};
  std::deque<std::pair<TileKey, DescriptorLevel>> queue;
  for (const TileKey& r : ds->info.roots) queue.push_back({r, DescriptorLevel{}});
  size_t done = 0;
  while (!queue.empty()) {
    auto [k, entry] = queue.front();
    queue.pop_front();
    const size_t before = rep.problems.size();
    w.file(k, entry.name.empty() ? nullptr : &entry, queue);
    ++done;
    if (progress) progress("inspect", done, done + queue.size());
    if (!check && rep.problems.size() > before)
      return Status::input_error(rep.problems.back().file + ": " + rep.problems.back().message);
  }
  if (check) {
    w.cracks();
    pager_problems(dir, w.seen_tiles, rep);
  }
  return rep;
}

std::string format_report(const InspectReport& r, const fs::path& dataset) {
  std::ostringstream o;
  const DatasetInfo& i = r.info;
  o << "dataset   " << dataset.string() << "\n";
  o << "software  " << i.software << "\n";
  o << "crs       " << crs_display_name(i.hcs)
    << (i.vcs.empty() ? "" : " + " + crs_display_name(i.vcs)) << "\n";
  o << "format    " << i.format << ", leaf level " << i.grid.leaf_level << " ("
    << format_fixed(i.grid.leaf_size, 1) << " m tiles), root level " << i.root_level << ", "
    << i.roots.size() << " root tile(s)\n";
  o << "extent    x " << format_fixed(i.extent.min[0], 2) << " .. "
    << format_fixed(i.extent.max[0], 2) << ", y " << format_fixed(i.extent.min[1], 2) << " .. "
    << format_fixed(i.extent.max[1], 2) << ", z " << format_fixed(i.extent.min[2], 2) << " .. "
    << format_fixed(i.extent.max[2], 2) << "\n";
  o << "size      " << format_fixed(double(r.bytes) / (1024.0 * 1024.0), 1) << " MiB on disk\n";
  o << "level  tile size      tiles   files    vertices   triangles\n";
  InspectLevel tot;
  for (const auto& [L, lv] : r.levels) {
    char line[160];
    std::snprintf(line, sizeof line, "%5d  %7.1f m  %9zu %7zu %11zu %11zu\n", L,
                  i.grid.tile_size(L), lv.tiles, lv.files, lv.vertices, lv.triangles);
    o << line;
    tot.tiles += lv.tiles, tot.files += lv.files, tot.vertices += lv.vertices,
        tot.triangles += lv.triangles;
  }
  char line[160];
  std::snprintf(line, sizeof line, "total             %9zu %7zu %11zu %11zu\n", tot.tiles,
                tot.files, tot.vertices, tot.triangles);
  o << line;
  return o.str();
}

std::string report_json(const InspectReport& r) {
  JsonWriter j;
  const DatasetInfo& i = r.info;
  j.begin_object();
  j.key("software").value(i.software);
  j.key("hcs").value(i.hcs);
  j.key("vcs").value(i.vcs);
  j.key("format").value(i.format);
  j.key("leaf_level").value(i.grid.leaf_level);
  j.key("leaf_size").value(i.grid.leaf_size);
  j.key("root_level").value(i.root_level);
  j.key("extent").begin_array();
  for (double v : {i.extent.min[0], i.extent.min[1], i.extent.min[2], i.extent.max[0],
                   i.extent.max[1], i.extent.max[2]})
    j.value(v, 3);
  j.end_array();
  j.key("bytes").value(static_cast<long long>(r.bytes));
  j.key("levels").begin_array();
  for (const auto& [L, lv] : r.levels) {
    j.begin_object();
    j.key("level").value(L);
    j.key("tile_size").value(i.grid.tile_size(L), 3);
    j.key("tiles").value(lv.tiles);
    j.key("files").value(lv.files);
    j.key("vertices").value(lv.vertices);
    j.key("triangles").value(lv.triangles);
    j.key("geometries").value(lv.geometries);
    j.end_object();
  }
  j.end_array();
  j.key("problems").begin_array();
  for (const Problem& p : r.problems) {
    j.begin_object();
    j.key("file").value(p.file);
    j.key("node").value(p.node);
    j.key("message").value(p.message);
    j.end_object();
  }
  j.end_array();
  j.end_object();
  return j.str();
}

}  // namespace r3dm
