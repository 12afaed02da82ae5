#include "compiler/footprint_geojson.h"

#include <ogrsf_frmts.h>

#include <mutex>
#include <optional>

#include "compiler/crs.h"
#include "compiler/footprint_rings.h"
#include "compiler/geojson_ids.h"
#include "runtime/bounded_read.h"
#include "runtime/crs_check.h"
#include "runtime/input_file.h"

namespace r3dm {

namespace {

void register_ogr() {
  static std::once_flag once;
  std::call_once(once, [] {
    GDALAllRegister();
    CPLSetErrorHandler(CPLQuietErrorHandler);
  });
  gdal_proj_offline();
}

// The file, opened with GDAL's GeoJSON driver only; nullptr after an error at `key`. A
// "GeoJSON" that is really a VRT, a shapefile or a /vsi path must not make GDAL open other files
// on the manifest's behalf. `text` gets the file's bytes as read for the crs gate ("" when it
// could not be read so: GDAL then reports why).
std::unique_ptr<GDALDataset> open_geojson(const std::string& file, const SNode& key,
                                          ValidateContext& ctx, std::string& text) {
  register_ogr();
  // GDAL's driver reads every "crs" member while opening, and a grid file named there is
  // opened then (a FIFO blocks): the same gate as the manifest's crs, before GDAL sees it.
  if (auto read = read_file_bounded(file, input_limit(InputKind::kGeoJson)); read.ok()) {
    text = std::move(*read);
    if (std::string why = geojson_crs_problem(text); !why.empty()) {
      ctx.diags.error(key.loc, "GeoJSON '" + key.str + "': " + why);
      return nullptr;
    }
  }
  static const char* const kDrivers[] = {"GeoJSON", nullptr};
  CPLErrorReset();
  std::unique_ptr<GDALDataset> ds(GDALDataset::Open(
      file.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY | GDAL_OF_VERBOSE_ERROR, kDrivers));
  if (ds && ds->GetLayerCount() >= 1) return ds;
  std::string m = CPLGetLastErrorMsg();
  // GDAL names the file by its absolute path; the manifest's own spelling reads better.
  for (size_t at; (at = m.find(file)) != std::string::npos;) m.replace(at, file.size(), key.str);
  if (m.find("not recognized as a supported file format") != std::string::npos)
    m = "it is not GeoJSON (only GDAL's GeoJSON driver is used for footprints)";
  ctx.diags.error(key.loc,
                  "cannot read GeoJSON '" + key.str + "'" + (m.empty() ? std::string() : ": " + m));
  return nullptr;
}

// The layer's CRS: its authority code, else its WKT, else OGC:CRS84 (RFC 7946). EPSG:4326 is
// read as OGC:CRS84, since GeoJSON's axis order is longitude, latitude.
std::string geojson_crs(OGRLayer& layer) {
  const OGRSpatialReference* srs = layer.GetSpatialRef();
  if (!srs) return "OGC:CRS84";
  const char* auth = srs->GetAuthorityName(nullptr);
  const char* code = srs->GetAuthorityCode(nullptr);
  if (auth && code) {
    const std::string crs = std::string(auth) + ":" + code;
    return crs == "EPSG:4326" ? "OGC:CRS84" : crs;
  }
  char* wkt = nullptr;
  srs->exportToWkt(&wkt);
  std::string crs = wkt ? wkt : "";
  CPLFree(wkt);
  return crs;
}

// The feature filter of a geojson footprint: feature_id, or property = value.
struct FeatureFilter {
  const SNode* fid = nullptr;
  const SNode* prop = nullptr;
  const SNode* val = nullptr;
  std::vector<std::string> seen_ids;  // the first few, for "no feature with id ..."
  // The features' ids as written (geojson_ids.h), when the text was read for them.
  std::optional<std::vector<std::optional<std::string>>> ids;

  std::string wanted_id() const {
    return fid->is_string() ? fid->str : std::to_string(fid->integer);
  }
  // Feature `no` (1-based, file order)'s id: as written, else GDAL's "id" field, else its FID
  // (an integer "id" member; GDAL's own number when there is none); "" for none written.
  std::string id_of(OGRFeature& f, size_t no) const {
    if (ids) return no - 1 < ids->size() ? (*ids)[no - 1].value_or("") : "";
    const int idx = f.GetFieldIndex("id");
    return idx >= 0 ? f.GetFieldAsString(idx) : std::to_string(f.GetFID());
  }
  bool selects(OGRFeature& f, size_t no) {
    if (fid) {
      const std::string have = id_of(f, no);
      if (seen_ids.size() < 5) seen_ids.push_back(have.empty() ? "(none)" : have);
      if (have.empty() || have != wanted_id()) return false;
    }
    if (prop) {
      const int idx = f.GetFieldIndex(prop->str.c_str());
      if (idx < 0 || val->str != f.GetFieldAsString(idx)) return false;
    }
    return true;
  }
};

// The polygons of one selected feature into `out`; false after an error. `id`: the id
// feature_id matches (FeatureFilter::id_of), "" for none.
bool feature_polygons(const OGRFeature& f, size_t feature_no, const std::string& id,
                      const SNode& key, ValidateContext& ctx, bool geographic, Footprint& out) {
  const OGRGeometry* g = f.GetGeometryRef();
  // (Its place in the file, 1-based, and the id feature_id matches.)
  const std::string feature =
      "feature " + std::to_string(feature_no) + (id.empty() ? "" : " (id " + id + ")");
  std::vector<const OGRPolygon*> polys;
  if (g && wkbFlatten(g->getGeometryType()) == wkbPolygon) {
    polys.push_back(g->toPolygon());
  } else if (g && wkbFlatten(g->getGeometryType()) == wkbMultiPolygon) {
    for (const OGRPolygon* p : *g->toMultiPolygon()) polys.push_back(p);
  } else {
    ctx.diags.error(key.loc, "GeoJSON " + feature + " of '" + key.str + "' is " +
                                 (g ? std::string("a ") + g->getGeometryName()
                                    : std::string("without geometry")) +
                                 ", not a Polygon or MultiPolygon");
    return false;
  }
  bool ok = true;
  for (size_t pi = 0; pi < polys.size(); ++pi) {
    std::vector<RawRing> rings;
    auto add = [&](const OGRLinearRing* lr, const std::string& what) {
      RawRing r;
      r.where = key.loc;
      r.must_close = true;
      r.label = "GeoJSON '" + key.str + "' " + feature +
                (polys.size() > 1 ? " polygon " + std::to_string(pi + 1) : "") + " " + what;
      for (int k = 0; lr && k < lr->getNumPoints(); ++k)
        r.points.push_back({lr->getX(k), lr->getY(k)});
      rings.push_back(std::move(r));
    };
    add(polys[pi]->getExteriorRing(), "outer ring");
    for (int h = 0; h < polys[pi]->getNumInteriorRings(); ++h)
      add(polys[pi]->getInteriorRing(h), "hole " + std::to_string(h + 1));
    ok = add_polygon(rings, ctx, geographic, true, out) && ok;
  }
  return ok;
}

}  // namespace

// Reads the polygons of a GeoJSON file. out.crs: the footprint's crs key when set (it wins
// over the file's, for the checks too), else the file's crs member, else OGC:CRS84.
bool read_geojson(const SNode& t, const std::string& file, ValidateContext& ctx, Footprint& out,
                  bool& geographic) {
  const SNode* key = t.get("geojson");
  std::string text;
  auto ds = open_geojson(file, *key, ctx, text);
  if (!ds) return false;
  OGRLayer* layer = ds->GetLayer(0);
  if (out.crs.empty()) {
    out.crs = geojson_crs(*layer);
    geographic = describe_crs(out.crs).geographic;
  }
  FeatureFilter filter{t.get("feature_id"), t.get("property"), t.get("value"), {}, {}};
  // (The ids as written, from the text: up to a size whose JSON tree stays small; beyond it,
  // GDAL's id field, else its FID.)
  constexpr size_t kIdsReadUpTo = size_t(16) << 20;
  if (!text.empty() && text.size() <= kIdsReadUpTo) filter.ids = geojson_feature_ids(text);
  if ((filter.prop != nullptr) != (filter.val != nullptr)) {
    ctx.diags.error((filter.prop ? filter.prop : filter.val)->key_loc,
                    "'property' and 'value' go together: give both to filter GeoJSON features");
    return false;
  }
  size_t matched = 0, feature_no = 0;
  bool ok = true;
  layer->ResetReading();
  for (auto& f : *layer) {
    ++feature_no;
    if (!filter.selects(*f, feature_no)) continue;
    ++matched;
    ok = feature_polygons(*f, feature_no, filter.id_of(*f, feature_no), *key, ctx, geographic,
                          out) &&
         ok;
  }
  if (matched == 0 && filter.fid && !filter.prop) {
    std::string list;
    for (const std::string& id : filter.seen_ids) list += (list.empty() ? "'" : ", '") + id + "'";
    if (feature_no > filter.seen_ids.size()) list += ", ...";
    ctx.diags.error(filter.fid->loc, "GeoJSON '" + key->str + "' has no feature with id '" +
                                         filter.wanted_id() + "'" +
                                         (list.empty() ? std::string(" (it has no features)")
                                                       : "; its " + std::to_string(feature_no) +
                                                             " feature(s) have ids " + list));
    return false;
  }
  if (matched == 0) {
    ctx.diags.error(key->loc,
                    "GeoJSON '" + key->str + "' has no " +
                        (filter.fid || filter.prop ? "feature matching the filter" : "feature"));
    return false;
  }
  return ok;
}

}  // namespace r3dm
