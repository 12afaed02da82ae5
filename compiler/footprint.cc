#include "compiler/footprint.h"

#include <algorithm>
#include <cmath>

#include "compiler/crs.h"
#include "compiler/footprint_geojson.h"
#include "compiler/footprint_rings.h"
#include "compiler/ring_check.h"
#include "compiler/wkt.h"
#include "runtime/bounded_read.h"
#include "runtime/crs_check.h"
#include "runtime/input_file.h"

namespace r3dm {

const TableDecl& footprint_decl() {
  static const TableDecl d{
      "footprint",
      {
          {"crs", KeyType::kString, false,
           "CRS of these coordinates (default: the manifest's crs)"},
          {"polygon", KeyType::kPoints, false,
           "outer ring as [[x, y], ...]; closing point optional"},
          {"holes", KeyType::kRings, false, "holes of the polygon, each [[x, y], ...]"},
          {"wkt", KeyType::kString, false, "POLYGON or MULTIPOLYGON as WKT"},
          {"geojson", KeyType::kPath, false,
           "GeoJSON file (RFC 7946: EPSG:4326 unless it has a crs member)"},
          {"feature_id", KeyType::kId, false, "use only the GeoJSON feature with this id"},
          {"property", KeyType::kString, false,
           "use only GeoJSON features whose property of this name ..."},
          {"value", KeyType::kString, false, "... equals this value (compared as text)"},
      }};
  return d;
}

double signed_area(const Ring& r) {
  double a = 0;
  for (size_t i = 0, n = r.size(); i < n; ++i) {
    const Point2& p = r[i];
    const Point2& q = r[(i + 1) % n];
    a += p[0] * q[1] - q[0] * p[1];
  }
  return 0.5 * a;
}

namespace {

std::string pt(const Point2& p) {
  char b[96];
  std::snprintf(b, sizeof b, "(%.10g %.10g)", p[0], p[1]);
  return b;
}

// Checks one ring and returns it cleaned (no closing point, no repeats); false on error.
bool clean_ring(const RawRing& raw, ValidateContext& ctx, bool geographic, Ring& out) {
  // (One error per ring, at its first vertex out of range, with how many more are.)
  size_t bad = 0, first = 0;
  for (size_t i = 0; i < raw.points.size(); ++i) {
    const Point2& p = raw.points[i];
    const bool finite = std::isfinite(p[0]) && std::isfinite(p[1]);
    if (finite && (geographic ? std::fabs(p[0]) <= 180 && std::fabs(p[1]) <= 90
                              : std::fabs(p[0]) <= 1e8 && std::fabs(p[1]) <= 1e8))
      continue;
    if (bad++ == 0) first = i;
  }
  if (bad > 0) {
    const Point2& p = raw.points[first];
    const std::string more = more_like_it(bad, raw.points.size(), "vertices");
    std::string why;
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]))
      why = " is not a finite number" + more;
    else if (!geographic)
      why = " " + pt(p) + " is out of range for a projected CRS (|x|, |y| <= 1e8 m)" + more;
    else
      why = " " + pt(p) +
            " is out of range for a geographic CRS (longitude -180..180, latitude -90..90)" + more +
            (std::fabs(p[0]) > 360 || std::fabs(p[1]) > 360
                 ? "; projected coordinates? give their CRS with the footprint's 'crs' key "
                   "(GeoJSON without a crs member is longitude, latitude)"
                 : "");
    ctx.diags.error(raw.at(first), raw.label + ": vertex " + std::to_string(first + 1) + why);
    return false;
  }
  Ring r = raw.points;
  if (raw.must_close) {
    if (r.size() < 2 || r.front() != r.back()) {
      ctx.diags.error(raw.at(r.empty() ? 0 : r.size() - 1),
                      raw.label + " is not closed: its last point must repeat the first " +
                          (r.empty() ? "" : pt(r.front())));
      return false;
    }
  }
  if (r.size() > 1 && r.front() == r.back()) r.pop_back();
  Ring d;
  for (const Point2& p : r)
    if (d.empty() || p != d.back()) d.push_back(p);
  while (d.size() > 1 && d.front() == d.back()) d.pop_back();
  if (d.size() < 3) {
    ctx.diags.error(raw.where, raw.label + " needs at least 3 distinct points, has " +
                                   std::to_string(d.size()));
    return false;
  }
  const size_t n = d.size();
  double minx = d[0][0], maxx = minx, miny = d[0][1], maxy = miny;
  for (const Point2& p : d)
    minx = std::min(minx, p[0]), maxx = std::max(maxx, p[0]), miny = std::min(miny, p[1]),
    maxy = std::max(maxy, p[1]);
  const double scale = std::max(maxx - minx, maxy - miny);
  const bool zero_area = std::fabs(signed_area(d)) <= 1e-12 * scale * scale || scale == 0;
  if (const RingCrossing c = ring_crossing(d); c.found && (c.has_edges || !zero_area)) {
    if (c.has_edges)
      ctx.diags.error(raw.where, raw.label + " crosses itself: edge " + pt(d[c.a]) + "-" +
                                     pt(d[(c.a + 1) % n]) + " intersects edge " + pt(d[c.b]) + "-" +
                                     pt(d[(c.b + 1) % n]));
    else
      ctx.diags.error(raw.where,
                      raw.label + " crosses itself near " + pt(c.at) + " (" + c.reason + ")");
    return false;
  }
  if (zero_area) {
    ctx.diags.error(raw.where, raw.label + " has zero area (its points are collinear)");
    return false;
  }
  out = std::move(d);
  return true;
}

// Builds one polygon from its raw rings (first = outer); false on error.
bool make_polygon(const std::vector<RawRing>& rings, ValidateContext& ctx, bool geographic,
                  bool ordered_rings, Polygon& out) {
  std::vector<Ring> clean(rings.size());
  bool ok = true;
  for (size_t i = 0; i < rings.size(); ++i)
    ok = clean_ring(rings[i], ctx, geographic, clean[i]) && ok;
  if (!ok) return false;
  out.outer = clean[0];
  if (signed_area(out.outer) < 0) std::reverse(out.outer.begin(), out.outer.end());
  for (size_t i = 1; i < clean.size(); ++i) {
    Ring h = clean[i];
    const bool inside = relate_rings(out.outer, h) == RingRelation::kInside;
    if (!inside) {
      if (ordered_rings && point_in_ring(out.outer[0], h))
        ctx.diags.error(rings[i].where,
                        rings[0].label + " lies inside " + rings[i].label +
                            ": rings are mis-ordered, the outer ring must come first");
      else
        ctx.diags.error(rings[i].where, rings[i].label + " is not inside the outer ring");
      ok = false;
      continue;
    }
    for (size_t j = 1; j < i; ++j)
      if (relate_rings(clean[j], h) != RingRelation::kApart) {
        ctx.diags.error(rings[i].where, rings[i].label + " overlaps " + rings[j].label);
        ok = false;
      }
    if (signed_area(h) > 0) std::reverse(h.begin(), h.end());
    out.holes.push_back(std::move(h));
  }
  return ok;
}

}  // namespace

// make_polygon, the polygon appended to the footprint's; false on error.
bool add_polygon(const std::vector<RawRing>& rings, ValidateContext& ctx, bool geographic,
                 bool ordered_rings, Footprint& out) {
  Polygon p;
  if (!make_polygon(rings, ctx, geographic, ordered_rings, p)) return false;
  out.polygons.push_back(std::move(p));
  return true;
}

namespace {

// A ring from [[x, y], ...]; false if a point is malformed (validation reported it).
bool ring_from_points(const SNode& arr, const std::string& label, RawRing& r) {
  r.where = arr.loc;
  r.label = label;
  for (const SNode& p : arr.items) {
    if (!p.is_array() || p.items.size() != 2 || !p.items[0].is_number() || !p.items[1].is_number())
      return false;
    r.points.push_back({p.items[0].number, p.items[1].number});
    r.locs.push_back(p.loc);
  }
  return arr.is_array();
}

// Locations of bytes inside a string value (best effort: TOML and XML quote it). The quoting
// is looked at once, so a WKT string of n vertices costs O(n), not O(n x its length).
struct StringLocs {
  explicit StringLocs(const SNode& s) : base(s.loc) {
    const std::string line = base.file ? base.file->line_text(base.line) : "";
    const size_t start = size_t(std::max(base.col, 1) - 1);
    quoted = start < line.size() && (line[start] == '"' || line[start] == '\'');
    single_line = s.str.find('\n') == std::string::npos;
  }
  Loc at(size_t offset) const {
    Loc l = base;
    if (single_line) l.col += int(offset) + (quoted ? 1 : 0);
    return l;
  }
  Loc base;
  bool quoted = false, single_line = true;
};

// Exactly one of polygon, wkt and geojson, and only the keys that go with it.
bool one_source(const SNode& t, ValidateContext& ctx) {
  const SNode* poly = t.get("polygon");
  const SNode* gj = t.get("geojson");
  const int sources = int(poly != nullptr) + int(t.get("wkt") != nullptr) + int(gj != nullptr);
  if (sources != 1) {
    ctx.diags.error(
        t.key_loc, sources == 0
                       ? "footprint needs one of 'polygon', 'wkt' or 'geojson'"
                       : "footprint has more than one of 'polygon', 'wkt' and 'geojson'; keep one");
    return false;
  }
  if (const SNode* h = t.get("holes"); h && !poly) {
    ctx.diags.error(h->key_loc,
                    "'holes' go with 'polygon' (WKT and GeoJSON carry their own holes)");
    return false;
  }
  for (const char* k : {"feature_id", "property", "value"})
    if (const SNode* v = t.get(k); v && !gj) {
      ctx.diags.error(v->key_loc,
                      std::string("'") + k + "' filters GeoJSON features; it needs 'geojson'");
      return false;
    }
  return true;
}

// The footprint's own crs key (out.crs, `geographic`), or the manifest's; false after an error.
bool footprint_crs(const SNode& t, ValidateContext& ctx, Footprint& out, bool& geographic) {
  geographic = ctx.crs_geographic;
  if (const SNode* c = t.get("crs"); c && c->is_string()) {
    const CrsInfo info = describe_crs(c->str);
    if (!info.ok) {
      ctx.diags.error(c->loc, info.refused
                                  ? "CRS '" + c->str + "' is not accepted: " + info.error
                                  : "unknown CRS '" + c->str + "' (PROJ: " + info.error + ")");
      return false;
    }
    out.crs = c->str;
    geographic = info.geographic;
  } else if (!ctx.crs_valid && !ctx.crs_given && !t.get("geojson")) {
    ctx.diags.error(t.key_loc,
                    "footprint coordinates have no CRS: set 'crs' at the top of the manifest or "
                    "in the footprint");
    return false;
  }
  return true;
}

bool polygon_footprint(const SNode& t, const SNode& poly, ValidateContext& ctx, bool geographic,
                       Footprint& out) {
  out.origin = "polygon";
  std::vector<RawRing> rings(1);
  if (!ring_from_points(poly, "polygon", rings[0])) return false;
  if (const SNode* h = t.get("holes"))
    for (size_t i = 0; i < h->items.size(); ++i) {
      rings.emplace_back();
      if (!ring_from_points(h->items[i], "hole " + std::to_string(i + 1), rings.back()))
        return false;
    }
  return add_polygon(rings, ctx, geographic, false, out);
}

bool wkt_footprint(const SNode& wkt, ValidateContext& ctx, bool geographic, Footprint& out) {
  out.origin = "wkt";
  std::vector<WktPolygon> polys;
  std::string err;
  size_t at = 0;
  if (!parse_wkt(wkt.str, polys, err, at)) {
    ctx.diags.error(StringLocs(wkt).at(at), "WKT: " + err);
    return false;
  }
  bool ok = true;
  const StringLocs locs(wkt);
  for (size_t pi = 0; pi < polys.size(); ++pi) {
    std::vector<RawRing> rings;
    for (size_t ri = 0; ri < polys[pi].rings.size(); ++ri) {
      RawRing r;
      r.points = polys[pi].rings[ri].points;
      for (size_t off : polys[pi].rings[ri].offsets) r.locs.push_back(locs.at(off));
      r.where = r.locs.empty() ? wkt.loc : r.locs[0];
      r.must_close = true;
      r.label = std::string("WKT ") +
                (polys.size() > 1 ? "polygon " + std::to_string(pi + 1) + " " : "") +
                (ri == 0 ? "outer ring" : "ring " + std::to_string(ri + 1));
      rings.push_back(std::move(r));
    }
    ok = add_polygon(rings, ctx, geographic, true, out) && ok;
  }
  return ok;
}

}  // namespace

bool read_footprint(const SNode& t, ValidateContext& ctx, Footprint& out) {
  out.loc = t.loc;
  if (!one_source(t, ctx)) return false;
  bool geographic = false;
  if (!footprint_crs(t, ctx, out, geographic)) return false;
  if (const SNode* poly = t.get("polygon"))
    return polygon_footprint(t, *poly, ctx, geographic, out);
  if (const SNode* wkt = t.get("wkt")) return wkt_footprint(*wkt, ctx, geographic, out);
  auto file = ctx.path(t, "geojson", "GeoJSON file", InputKind::kGeoJson);
  if (!file) return false;
  out.origin = "geojson:" + t.get("geojson")->str;
  return read_geojson(t, *file, ctx, out, geographic);
}

GroundPoints footprint_ground(const Footprint& fp) {
  GroundPoints g{fp.crs, {}};
  for (const Polygon& p : fp.polygons)
    g.points.insert(g.points.end(), p.outer.begin(), p.outer.end());
  return g;
}

}  // namespace r3dm
