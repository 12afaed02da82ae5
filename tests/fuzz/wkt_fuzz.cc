// libFuzzer target: the WKT footprint reader must never crash, and its error offsets stay in range.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "compiler/wkt.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<r3dm::WktPolygon> out;
  std::string err;
  size_t at = 0;
  if (!r3dm::parse_wkt(text, out, err, at) && at > text.size()) std::abort();
  return 0;
}
