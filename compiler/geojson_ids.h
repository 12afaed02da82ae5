#pragma once
// The ids of a GeoJSON file's features, as a footprint's `feature_id` matches them. GDAL's
// GeoJSON driver turns an integer "id" member into the feature's FID, but numbers features
// without one 0, 1, 2, ... too, so its FID cannot tell an id the author wrote from a position:
// matching it made `feature_id = 2` select the feature whose id field is "2" and, as well, the
// third feature of a file whose ids are strings. The ids are therefore read from the text.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace r3dm {

// Per feature, in file order (a FeatureCollection's "features", or one Feature): its "id" member
// (RFC 7946: a string, or a number as written), else its properties' "id" (the id field QGIS
// and ogr2ogr write); nullopt for a feature with neither. nullopt as a whole when the text is not
// strict JSON or not a Feature or FeatureCollection (GDAL, more lenient, may still read it).
std::optional<std::vector<std::optional<std::string>>> geojson_feature_ids(std::string_view text);

}  // namespace r3dm
