// Footprint validity at scale: one ring of N vertices (default 1e6) checked by GEOS
// (ring_crossing), and the same polygon validated end to end (parse + checks) from an XML
// polygon, a WKT string, a GeoJSON file and an inline TOML polygon. The target is under 5 s
// for 1e6 vertices.
//
//   build/bench/ring_bench [VERTICES]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "compiler/ring_check.h"
#include "compiler/validate.h"

using namespace r3dm;
namespace fs = std::filesystem;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

Ring wavy_ring(size_t n) {
  Ring r;
  for (size_t i = 0; i < n; ++i) {
    const double t = 2 * M_PI * double(i) / double(n);
    const double radius = 1000 * (1 + 0.2 * std::sin(37 * t));
    r.push_back({536000 + radius * std::cos(t), 6474000 + radius * std::sin(t)});
  }
  return r;
}

void validate_file(const fs::path& manifest, const char* what) {
  const auto t0 = std::chrono::steady_clock::now();
  Diagnostics d;
  Manifest m;
  const bool ok = load_manifest(manifest.string(), ValidateOptions{}, d, m);
  std::printf("%-34s %8.2f s  %s\n", what, seconds_since(t0),
              ok ? "ok" : d.render().substr(0, 200).c_str());
}

}  // namespace

int main(int argc, char** argv) {
  const size_t n = argc > 1 ? size_t(std::atoll(argv[1])) : 1000000;
  const Ring r = wavy_ring(n);
  auto t0 = std::chrono::steady_clock::now();
  const RingCrossing c = ring_crossing(r);
  std::printf("ring_crossing, %zu vertices        %8.2f s  %s\n", n, seconds_since(t0),
              c.found ? "crossing" : "simple");
  // A comb: one short monotone chain per tooth, GEOS's hardest simple case of this size.
  Ring comb;
  for (size_t k = 0; comb.size() + 4 <= n - 2; ++k) {
    const double x = 536000 + 2.0 * double(k);
    for (const Point2& p :
         {Point2{x, 6474000}, Point2{x, 6474010}, Point2{x + 1, 6474010}, Point2{x + 1, 6474000}})
      comb.push_back(p);
  }
  comb.push_back({comb.back()[0], 6473995});
  comb.push_back({536000, 6473995});
  t0 = std::chrono::steady_clock::now();
  const RingCrossing cc = ring_crossing(comb);
  std::printf("ring_crossing, comb of %zu         %8.2f s  %s\n", comb.size(), seconds_since(t0),
              cc.found ? "crossing" : "simple");
  Ring bad = r;
  bad[n / 2] = {536000 + 1500, 6474000};
  t0 = std::chrono::steady_clock::now();
  const RingCrossing cb = ring_crossing(bad);
  std::printf("ring_crossing, one crossing       %8.2f s  %s\n", seconds_since(t0),
              cb.has_edges ? "edges found" : "?");

  const fs::path dir = fs::temp_directory_path() / "r3dm-ring-bench";
  fs::create_directories(dir);
  {
    std::ofstream g(dir / "big.geojson");
    g << "{\"type\":\"FeatureCollection\",\"crs\":{\"type\":\"name\",\"properties\":{\"name\":"
         "\"urn:ogc:def:crs:EPSG::3006\"}},"
         "\"features\":[{\"type\":\"Feature\",\"properties\":{},\"geometry\":{\"type\":\"Polygon\","
         "\"coordinates\":[[";
    char b[64];
    for (size_t i = 0; i <= n; ++i) {
      std::snprintf(b, sizeof b, "%s[%.3f,%.3f]", i ? "," : "", r[i % n][0], r[i % n][1]);
      g << b;
    }
    g << "]]}}]}\n";
    std::ofstream(dir / "geojson.toml")
        << "schema_version = 1\ncrs = \"EPSG:3006\"\n\n[[edit]]\nid = \"a\"\nkind = "
           "\"offset\"\ndz = 1.0\n\n[edit.footprint]\ngeojson = \"big.geojson\"\n";
    std::ofstream t(dir / "inline.toml");
    t << "schema_version = 1\ncrs = \"EPSG:3006\"\n\n[[edit]]\nid = \"a\"\nkind = \"offset\"\ndz = "
         "1.0\n\n"
         "[edit.footprint]\npolygon = [\n";
    for (size_t i = 0; i < n; ++i) {
      std::snprintf(b, sizeof b, "[%.3f, %.3f],\n", r[i][0], r[i][1]);
      t << b;
    }
    t << "]\n";
  }
  {
    std::ofstream x(dir / "polygon.xml");
    x << "<?xml version=\"1.0\"?>\n<r3dm_edit schema_version=\"1\">\n  <crs>EPSG:3006</crs>\n  "
         "<edit id=\"a\" "
         "kind=\"offset\">\n    <dz>1</dz>\n    <footprint><polygon>\n";
    char b[96];
    for (size_t i = 0; i < n; ++i) {
      std::snprintf(b, sizeof b, "      <point>%.3f %.3f</point>\n", r[i][0], r[i][1]);
      x << b;
    }
    x << "    </polygon></footprint>\n  </edit>\n</r3dm_edit>\n";
    std::ofstream w(dir / "wkt.toml");
    w << "schema_version = 1\ncrs = \"EPSG:3006\"\n\n[[edit]]\nid = \"a\"\nkind = \"offset\"\ndz = "
         "1.0\n\n"
         "[edit.footprint]\nwkt = \"POLYGON ((";
    for (size_t i = 0; i <= n; ++i) {
      std::snprintf(b, sizeof b, "%s%.3f %.3f", i ? ", " : "", r[i % n][0], r[i % n][1]);
      w << b;
    }
    w << "))\"\n";
  }
  validate_file(dir / "polygon.xml", "validate, XML polygon");
  validate_file(dir / "wkt.toml", "validate, WKT footprint");
  validate_file(dir / "geojson.toml", "validate, GeoJSON footprint");
  validate_file(dir / "inline.toml", "validate, inline TOML polygon");
  fs::remove_all(dir);
  return 0;
}
