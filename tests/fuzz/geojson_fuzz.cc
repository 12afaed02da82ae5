// libFuzzer target: the GeoJSON footprint path (GDAL's GeoJSON driver, ring checks, feature
// filters) must never crash or hang; every failure is a diagnostic.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "compiler/validate.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace fs = std::filesystem;
  static const fs::path dir =
      [] {
        const fs::path d =
            fs::temp_directory_path() / ("r3dm_geojson_fuzz_" + std::to_string(::getpid()));
        fs::create_directories(d);
        std::ofstream(d / "m.toml")
            << "schema_version = 1\ncrs = \"EPSG:3006\"\n\n[[edit]]\nid = \"a\"\nkind = "
               "\"offset\"\ndz = 1.0\n\n[edit.footprint]\ngeojson = \"f.geojson\"\n";
        std::ofstream(d / "id.toml")
            << "schema_version = 1\n\n[[edit]]\nid = \"a\"\nkind = \"flatten\"\n"
               "height = 3.0\n\n[edit.footprint]\ngeojson = \"f.geojson\"\nfeature_id = \"x\"\n";
        return d;
      }();
  static const struct Cleanup {
    ~Cleanup() {
      std::error_code ec;
      std::filesystem::remove_all(dir, ec);
    }
  } cleanup;
  {
    std::ofstream f(dir / "f.geojson", std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  }
  for (const char* m : {"m.toml", "id.toml"}) {
    r3dm::Diagnostics d;
    r3dm::Manifest out;
    const bool ok = r3dm::load_manifest((dir / m).string(), r3dm::ValidateOptions{}, d, out);
    if (!ok && !d.has_errors()) std::abort();
    (void)d.render();
  }
  return 0;
}
