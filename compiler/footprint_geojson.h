#pragma once
// A footprint's GeoJSON file, read with GDAL's GeoJSON driver: its CRS, the features a filter
// (feature_id, or property = value) selects, their polygons. Internal to the footprint reader.
#include <string>

#include "compiler/footprint.h"
#include "compiler/syntax.h"
#include "compiler/validate_context.h"

namespace r3dm {

// Reads the polygons of a GeoJSON file into `out`. out.crs: the footprint's crs key when set
// (it wins over the file's, for the checks too), else the file's crs member, else OGC:CRS84;
// `geographic` follows it. False after an error (reported at the footprint's keys).
bool read_geojson(const SNode& t, const std::string& file, ValidateContext& ctx, Footprint& out,
                  bool& geographic);

}  // namespace r3dm
