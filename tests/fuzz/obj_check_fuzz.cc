// libFuzzer target: the OBJ check (runtime/obj_check.h) must never crash or hang, and a
// problem's position stays inside the text it names.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "runtime/input_file.h"
#include "runtime/obj_check.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace fs = std::filesystem;
  // A root with nothing in it: every material library or texture the input names is either
  // missing or outside, so the target never reads files named by the input.
  static const fs::path root = [] {
    const fs::path r = r3dm::real_path(fs::temp_directory_path()) / "r3dm_obj_check_fuzz";
    fs::create_directories(r);
    return r;
  }();
  const std::string text(reinterpret_cast<const char*>(data), size);
  r3dm::ObjProblem where;
  const r3dm::Status s =
      r3dm::check_obj_text(text, "fuzz.obj", root, r3dm::ObjCheckOptions{root}, &where);
  if (!s.ok() && where.file == "fuzz.obj") {
    size_t lines = 1;
    for (char c : text) lines += c == '\n';
    if (where.line < 1 || size_t(where.line) > lines || where.col < 1) std::abort();
  }
  return 0;
}
