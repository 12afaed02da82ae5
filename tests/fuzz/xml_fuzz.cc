// libFuzzer target: the XML manifest reader and validation must never crash or hang.
#include <cstddef>
#include <cstdint>
#include <string>

#include "compiler/validate.h"
#include "compiler/xml_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  auto src = std::make_shared<r3dm::SourceFile>();
  src->path = "fuzz.xml";
  src->text.assign(reinterpret_cast<const char*>(data), size);
  r3dm::Diagnostics d;
  r3dm::SyntaxTree t;
  if (r3dm::read_xml(src, t, d)) r3dm::validate(t, r3dm::ValidateOptions{}, d);
  (void)d.render();
  return 0;
}
