#include "compiler/select.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "compiler/crs.h"
#include "compiler/dataset_view.h"
#include "compiler/footprint.h"
#include "compiler/region.h"
#include "runtime/bounds.h"
#include "runtime/json.h"

namespace r3dm {

namespace fs = std::filesystem;

bool selection_area(const std::vector<double>& bbox, const std::string& file,
                    const std::string& crs, const DatasetInfo& info, std::vector<PlanPolygon>& area,
                    Diagnostics& diags) {
  Footprint fp;
  if (!bbox.empty()) {
    if (bbox.size() != 4 || !(bbox[2] > bbox[0]) || !(bbox[3] > bbox[1])) {
      diags.error(Loc{}, "--bbox needs xmin ymin xmax ymax with xmin < xmax and ymin < ymax");
      return false;
    }
    fp.polygons.push_back(Polygon{
        {{bbox[0], bbox[1]}, {bbox[2], bbox[1]}, {bbox[2], bbox[3]}, {bbox[0], bbox[3]}}, {}});
    fp.crs = crs;
  } else {
    // The footprint file goes through the manifest's footprint reader: same checks, same messages.
    auto src = std::make_shared<SourceFile>();
    src->path = file;
    SNode t;
    t.type = SNode::Type::kTable;
    t.loc = t.key_loc = Loc{src, 0, 0};
    SNode v;
    v.type = SNode::Type::kString;
    v.loc = v.key_loc = t.loc;
    const bool geojson =
        fs::path(file).extension() == ".geojson" || fs::path(file).extension() == ".json";
    if (geojson) {
      v.key = "geojson";
      v.str = fs::absolute(file).string();
    } else {
      std::ifstream in(file);
      if (!in) {
        diags.error(Loc{}, file + ": cannot read");
        return false;
      }
      std::ostringstream s;
      s << in.rdbuf();
      v.key = "wkt";
      v.str = s.str();
      while (!v.str.empty() && std::isspace(static_cast<unsigned char>(v.str.back())))
        v.str.pop_back();
      src->text = v.str;
      v.loc.line = 1, v.loc.col = 1;
    }
    t.members.push_back(v);
    ValidateContext ctx{diags};
    ctx.allow_outside_paths = true;
    ctx.crs = crs.empty() ? info.hcs : crs;
    ctx.crs_valid = ctx.crs_given = true;
    ctx.crs_geographic = describe_crs(ctx.crs).geographic;
    if (!read_footprint(t, ctx, fp)) return false;
    if (fp.crs.empty()) fp.crs = ctx.crs;
  }
  const std::string from = fp.crs.empty() ? info.hcs : fp.crs;
  std::string err;
  auto tr = CrsTransform::create(from, info.hcs, &err);
  if (!tr) {
    diags.error(Loc{}, err);
    return false;
  }
  for (const Polygon& p : fp.polygons) {
    PlanPolygon q;
    auto ring = [&](const Ring& r, std::vector<PlanPoint>& o) {
      std::vector<std::array<double, 3>> pts;
      for (const Point2& x : r) pts.push_back({x[0], x[1], 0});
      if (!tr->apply(pts, &err)) return false;
      for (const auto& x : pts) o.push_back({x[0], x[1]});
      return true;
    };
    if (!ring(p.outer, q.outer)) return diags.error(Loc{}, err), false;
    for (const Ring& h : p.holes) {
      q.holes.emplace_back();
      if (!ring(h, q.holes.back())) return diags.error(Loc{}, err), false;
    }
    area.push_back(std::move(q));
  }
  return true;
}

std::vector<TileChain> select_tiles(const Dataset& ds, const std::vector<PlanPolygon>& area) {
  const TileGrid& g = ds.info.grid;
  Bounds2 box;
  for (const PlanPolygon& p : area) box.add_all(p.outer);
  std::vector<TileChain> out;
  if (area.empty()) return out;
  DatasetView view(ds);
  const TileKey a = g.key_at(g.leaf_level, box.min[0], box.min[1]),
                b = g.key_at(g.leaf_level, box.max[0], box.max[1]);
  for (int64_t y = a.y; y <= b.y; ++y)
    for (int64_t x = a.x; x <= b.x; ++x) {
      const TileKey k{g.leaf_level, x, y};
      // Touching only along a border does not select a tile.
      const double e = 1e-9 * g.leaf_size;
      if (!square_touches(area, g.min_x(k) + e, g.min_y(k) + e, g.max_x(k) - e, g.max_y(k) - e, 0))
        continue;
      if (!view.exists(k)) continue;
      TileChain c{k, {}};
      for (TileKey t = k; t.level >= ds.info.root_level; t = t.parent()) {
        c.levels.push_back({ds.info.file_path(ds.info.file_key(t)), t.name()});
        if (t.level == 0) break;
      }
      out.push_back(std::move(c));
    }
  std::sort(out.begin(), out.end(),
            [](const TileChain& p, const TileChain& q) { return p.leaf < q.leaf; });
  return out;
}

std::string chains_text(const std::vector<TileChain>& chains) {
  std::string s;
  for (const TileChain& c : chains) {
    s += c.leaf.name() + ":";
    for (const auto& [file, node] : c.levels) s += "  " + file + "#" + node;
    s += "\n";
  }
  s += std::to_string(chains.size()) + " finest tile(s)\n";
  return s;
}

std::string chains_json(const std::vector<TileChain>& chains) {
  JsonWriter j;
  j.begin_array();
  for (const TileChain& c : chains) {
    j.begin_object().key("tile").value(c.leaf.name()).key("levels").begin_array();
    for (const auto& [file, node] : c.levels)
      j.begin_object().key("file").value(file).key("node").value(node).end_object();
    j.end_array().end_object();
  }
  j.end_array();
  return j.str();
}

}  // namespace r3dm
