// libFuzzer target: the JSON reader of lock files (a previous build's OUT may have been edited or
// broken by hand) must never crash or recurse without bound; what it accepts, the lock reader
// takes apart without crashing either.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "runtime/exec/build_record.h"
#include "runtime/json_read.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  auto v = r3dm::parse_json(std::string_view(reinterpret_cast<const char*>(data), size));
  if (v.ok())
    for (const auto& [path, f] : (*v)["files"].members) (void)r3dm::exec::read_record(f);
  return 0;
}
