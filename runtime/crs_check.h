#pragma once
// The one gate every user- or dataset-supplied CRS text passes before PROJ or GDAL sees it.
// PROJ and GDAL open files that a CRS text names (a +nadgrids grid, an +init file, a WKT
// PARAMETERFILE, a file name or URL given to GDAL's SetFromUserInput): a FIFO there blocks
// forever and any readable file outside the manifest's folder would be read. Only definitions
// that cannot name a file pass.
#include <string>

struct pj_ctx;

namespace r3dm {

// "" when `text` is a CRS definition that cannot make PROJ or GDAL read a file or the network,
// else why not (one sentence, naming the offending part). Accepted:
//   - AUTHORITY:CODE of an authority in PROJ's database (EPSG:3006, OGC:CRS84, IGNF:LAMB93),
//     and compounds of them (EPSG:3006+5613, EPSG:3006+EPSG:5613);
//   - urn:ogc:def:crs:AUTHORITY:VERSION:CODE;
//   - WKT and PROJJSON that name no parameter file or grid;
//   - PROJ strings without +nadgrids, +geoidgrids, +init, +grids, +file or a grid-shift step.
// Everything else (file names, URLs, object names) is refused. "" text gives "" (callers say
// that an empty CRS is missing). Reads nothing but PROJ's own database.
std::string crs_text_problem(const std::string& text);

// Whether `text` is what crs_text_problem accepts.
inline bool crs_text_ok(const std::string& text) { return crs_text_problem(text).empty(); }

// A PROJ context for user-supplied CRSs: quiet, and without network access whatever the
// environment says (PROJ_NETWORK=ON would make a grid name an HTTP request). Destroy it with
// proj_context_destroy.
pj_ctx* offline_proj_context();

// Turns off network access for the PROJ contexts GDAL's OGRSpatialReference uses (once per
// process; later calls do nothing).
void gdal_proj_offline();

// The "crs" members anywhere in a GeoJSON text (GDAL reads a FeatureCollection's and each
// geometry's) checked as crs_text_problem does: "" when every one is a named CRS that passes
// (or there is none), else why not. Text that is not JSON gives "" (GDAL reports it).
std::string geojson_crs_problem(const std::string& json);

}  // namespace r3dm
