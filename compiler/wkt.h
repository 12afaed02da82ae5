#pragma once
// A strict reader of WKT POLYGON and MULTIPOLYGON text that reports where it fails.
#include <string>
#include <vector>

#include "compiler/manifest.h"

namespace r3dm {

struct WktRing {
  Ring points;                  // as written (closed rings repeat the first point)
  std::vector<size_t> offsets;  // byte offset of each point in the text
};
struct WktPolygon {
  std::vector<WktRing> rings;  // first = outer
};

// Parses POLYGON / MULTIPOLYGON (2-D, or Z/M/ZM with the extra ordinates ignored).
// On failure returns false with a message and the byte offset where the problem is.
bool parse_wkt(const std::string& text, std::vector<WktPolygon>& out, std::string& error,
               size_t& error_offset);

}  // namespace r3dm
