// libFuzzer target: the PLY check (runtime/ply_check.h) must never crash, hang or read past the
// bytes, whatever they claim (counts, list lengths, indices, formats).
#include <cstddef>
#include <cstdint>
#include <string>

#include "runtime/ply_check.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  (void)r3dm::check_ply_text(bytes, "fuzz.ply");
  return 0;
}
