#include "compiler/footprint_geojson.h"

#include <ogrsf_frmts.h>

#include <algorithm>
#include <map>
#include <memory>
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

}  // namespace

// A GeoJSON footprint file as read once (ValidateContext::geojson_files): what every footprint
// naming it selects from. Errors are kept to be reported at each footprint's own key.
struct GeoJsonFile {
  struct Feature {
    std::string id;  // as written (geojson_ids.h), else GDAL's "id" field, else its FID
    std::map<std::string, std::string> fields;  // each property as GDAL's string
    std::string not_polygon;  // "a Point", "without geometry", ...; "" for a (Multi)Polygon
    std::vector<std::vector<std::vector<P2>>> polygons;  // each: its outer ring, then its holes
  };
  std::string crs_problem;  // the crs gate's refusal
  bool opened = false;
  std::string open_error;  // GDAL's message, the file named by `file`
  std::string file, crs;
  std::vector<Feature> features;
  std::map<std::string, std::vector<size_t>> by_id;  // feature indices, in file order
};

namespace {

std::vector<P2> ring_points(const OGRLinearRing* lr) {
  std::vector<P2> pts;
  for (int k = 0; lr && k < lr->getNumPoints(); ++k) pts.push_back({lr->getX(k), lr->getY(k)});
  return pts;
}

GeoJsonFile::Feature feature_of(OGRFeature& f, const std::optional<std::string>& written) {
  GeoJsonFile::Feature out;
  const int idx = f.GetFieldIndex("id");
  out.id = written ? *written : idx >= 0 ? f.GetFieldAsString(idx) : std::to_string(f.GetFID());
  for (int i = 0; i < f.GetFieldCount(); ++i)
    if (f.IsFieldSetAndNotNull(i))
      out.fields[f.GetFieldDefnRef(i)->GetNameRef()] = f.GetFieldAsString(i);
  const OGRGeometry* g = f.GetGeometryRef();
  std::vector<const OGRPolygon*> polys;
  if (g && wkbFlatten(g->getGeometryType()) == wkbPolygon)
    polys.push_back(g->toPolygon());
  else if (g && wkbFlatten(g->getGeometryType()) == wkbMultiPolygon)
    for (const OGRPolygon* p : *g->toMultiPolygon()) polys.push_back(p);
  else
    out.not_polygon = g ? std::string("a ") + g->getGeometryName() : "without geometry";
  for (const OGRPolygon* p : polys) {
    std::vector<std::vector<P2>> rings{ring_points(p->getExteriorRing())};
    for (int h = 0; h < p->getNumInteriorRings(); ++h)
      rings.push_back(ring_points(p->getInteriorRing(h)));
    out.polygons.push_back(std::move(rings));
  }
  return out;
}

// Reads `file` whole: its crs, and every feature's id, properties and polygons.
std::shared_ptr<const GeoJsonFile> load_geojson(const std::string& file) {
  auto out = std::make_shared<GeoJsonFile>();
  out->file = file;
  register_ogr();
  std::string text;
  // GDAL's driver reads every "crs" member while opening, and a grid file named there is
  // opened then (a FIFO blocks): the same gate as the manifest's crs, before GDAL sees it.
  if (auto read = read_file_bounded(file, input_limit(InputKind::kGeoJson)); read.ok()) {
    text = std::move(*read);
    if (out->crs_problem = geojson_crs_problem(text); !out->crs_problem.empty()) return out;
  }
  // (The GeoJSON driver only: a "GeoJSON" that is really a VRT, a shapefile or a /vsi path must
  // not make GDAL open other files on the manifest's behalf.)
  static const char* const kDrivers[] = {"GeoJSON", nullptr};
  CPLErrorReset();
  std::unique_ptr<GDALDataset> ds(GDALDataset::Open(
      file.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY | GDAL_OF_VERBOSE_ERROR, kDrivers));
  if (!ds || ds->GetLayerCount() < 1) {
    out->open_error = CPLGetLastErrorMsg();
    return out;
  }
  out->opened = true;
  OGRLayer* layer = ds->GetLayer(0);
  out->crs = geojson_crs(*layer);
  // (The ids as written, from the text: up to a size whose JSON tree stays small; beyond it,
  // GDAL's id field, else its FID.)
  constexpr size_t kIdsReadUpTo = size_t(16) << 20;
  std::optional<std::vector<std::optional<std::string>>> ids;
  if (!text.empty() && text.size() <= kIdsReadUpTo) ids = geojson_feature_ids(text);
  layer->ResetReading();
  for (auto& f : *layer) {
    const size_t no = out->features.size();
    std::optional<std::string> written;
    if (ids) written = no < ids->size() ? (*ids)[no].value_or("") : "";
    out->features.push_back(feature_of(*f, written));
    if (!out->features.back().id.empty()) out->by_id[out->features.back().id].push_back(no);
  }
  return out;
}

// The polygons of selected feature `no` (0-based) into `out`; false after an error.
bool feature_polygons(const GeoJsonFile::Feature& f, size_t no, const SNode& key,
                      ValidateContext& ctx, bool geographic, Footprint& out) {
  // (Its place in the file, 1-based, and the id feature_id matches.)
  const std::string feature =
      "feature " + std::to_string(no + 1) + (f.id.empty() ? "" : " (id " + f.id + ")");
  if (!f.not_polygon.empty()) {
    ctx.diags.error(key.loc, "GeoJSON " + feature + " of '" + key.str + "' is " + f.not_polygon +
                                 ", not a Polygon or MultiPolygon");
    return false;
  }
  bool ok = true;
  for (size_t pi = 0; pi < f.polygons.size(); ++pi) {
    std::vector<RawRing> rings;
    for (size_t r = 0; r < f.polygons[pi].size(); ++r) {
      RawRing ring;
      ring.where = key.loc;
      ring.must_close = true;
      ring.label = "GeoJSON '" + key.str + "' " + feature +
                   (f.polygons.size() > 1 ? " polygon " + std::to_string(pi + 1) : "") + " " +
                   (r == 0 ? std::string("outer ring") : "hole " + std::to_string(r));
      ring.points = f.polygons[pi][r];
      rings.push_back(std::move(ring));
    }
    ok = add_polygon(rings, ctx, geographic, true, out) && ok;
  }
  return ok;
}

// The file's open errors, reported at `key` in the manifest's own spelling; false after one.
bool opened(const GeoJsonFile& g, const SNode& key, ValidateContext& ctx) {
  if (!g.crs_problem.empty()) {
    ctx.diags.error(key.loc, "GeoJSON '" + key.str + "': " + g.crs_problem);
    return false;
  }
  if (g.opened) return true;
  std::string m = g.open_error;
  // GDAL names the file by its absolute path; the manifest's own spelling reads better.
  for (size_t at; (at = m.find(g.file)) != std::string::npos;)
    m.replace(at, g.file.size(), key.str);
  if (m.find("not recognized as a supported file format") != std::string::npos)
    m = "it is not GeoJSON (only GDAL's GeoJSON driver is used for footprints)";
  ctx.diags.error(key.loc,
                  "cannot read GeoJSON '" + key.str + "'" + (m.empty() ? std::string() : ": " + m));
  return false;
}

}  // namespace

// Reads the polygons of a GeoJSON file. out.crs: the footprint's crs key when set (it wins
// over the file's, for the checks too), else the file's crs member, else OGC:CRS84.
bool read_geojson(const SNode& t, const std::string& file, ValidateContext& ctx, Footprint& out,
                  bool& geographic) {
  const SNode* key = t.get("geojson");
  std::shared_ptr<const GeoJsonFile>& cached = ctx.geojson_files[file];
  if (!cached) cached = load_geojson(file);
  const GeoJsonFile& g = *cached;
  if (!opened(g, *key, ctx)) return false;
  if (out.crs.empty()) {
    out.crs = g.crs;
    geographic = describe_crs(out.crs).geographic;
  }
  const SNode *fid = t.get("feature_id"), *prop = t.get("property"), *val = t.get("value");
  if ((prop != nullptr) != (val != nullptr)) {
    ctx.diags.error((prop ? prop : val)->key_loc,
                    "'property' and 'value' go together: give both to filter GeoJSON features");
    return false;
  }
  const std::string wanted =
      fid ? (fid->is_string() ? fid->str : std::to_string(fid->integer)) : "";
  std::vector<size_t> picked;
  if (fid) {
    if (auto it = g.by_id.find(wanted); it != g.by_id.end()) picked = it->second;
  } else {
    for (size_t i = 0; i < g.features.size(); ++i) picked.push_back(i);
  }
  if (prop)
    picked.erase(std::remove_if(picked.begin(), picked.end(),
                                [&](size_t i) {
                                  const auto& fields = g.features[i].fields;
                                  auto it = fields.find(prop->str);
                                  return it == fields.end() || it->second != val->str;
                                }),
                 picked.end());
  if (picked.empty() && fid && !prop) {
    std::string list;
    for (size_t i = 0; i < g.features.size() && i < 5; ++i)
      list += (list.empty() ? "'" : ", '") +
              (g.features[i].id.empty() ? std::string("(none)") : g.features[i].id) + "'";
    if (g.features.size() > 5) list += ", ...";
    ctx.diags.error(fid->loc, "GeoJSON '" + key->str + "' has no feature with id '" + wanted + "'" +
                                  (list.empty() ? std::string(" (it has no features)")
                                                : "; its " + std::to_string(g.features.size()) +
                                                      " feature(s) have ids " + list));
    return false;
  }
  if (picked.empty()) {
    ctx.diags.error(key->loc, "GeoJSON '" + key->str + "' has no " +
                                  (fid || prop ? "feature matching the filter" : "feature"));
    return false;
  }
  if (fid && picked.size() > 1) {
    std::string list;
    for (size_t i = 0; i < picked.size() && i < 5; ++i)
      list += (i ? ", " : "") + std::to_string(picked[i] + 1);
    ctx.diags.error(fid->loc, "GeoJSON '" + key->str + "' has " + std::to_string(picked.size()) +
                                  " features with id '" + wanted + "' (features " + list +
                                  (picked.size() > 5 ? ", ..." : "") +
                                  "): an id selects one feature; make the ids unique, or select "
                                  "by 'property' and 'value'");
    return false;
  }
  bool ok = true;
  for (size_t i : picked) ok = feature_polygons(g.features[i], i, *key, ctx, geographic, out) && ok;
  return ok;
}

}  // namespace r3dm
