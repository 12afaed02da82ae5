#pragma once
// Photogrammetry-like building blobs raised on any height source, for city-density benchmarks
// (issue 13): rotated boxes with noisy roofs and soft walls, some placed wall to wall, and their
// footprints as GeoJSON so that a manifest can flatten them again.
#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <vector>

#include "runtime/result.h"
#include "runtime/synth/height_source.h"

namespace r3dm {

struct BuildingBlob {
  std::array<double, 2> centre{0, 0};
  double half_w = 5, half_d = 5;  // half sizes along the blob's own axes, metres
  double angle = 0;               // of its w axis from east, radians
  double height = 10;             // roof above the ground, metres
  // The footprint: the box grown by the soft wall's half width, counter-clockwise.
  std::vector<std::array<double, 2>> footprint() const;
};

// Half the width of a blob's soft wall: its height rises from 0 to full across [-w, w] around
// the box's edge, as a photogrammetric mesh drapes over a wall.
inline constexpr double kSoftWall = 0.75;

// N blobs inside `extent` (xmin ymin xmax ymax, kept 10 m from its edge), deterministic for
// (n, extent, seed). About a third are placed against the previous blob (same angle, walls
// touching), the rest at random and may overlap.
std::vector<BuildingBlob> make_buildings(int n, const std::array<double, 4>& extent, uint64_t seed);

// `base` with the blobs on top: where blobs overlap the higher one wins. Queries are O(1) in
// the number of blobs (a bucket grid). Takes ownership of `base`.
std::unique_ptr<HeightSource> with_buildings(std::unique_ptr<HeightSource> base,
                                             std::vector<BuildingBlob> blobs, uint64_t seed);

// The footprints as a GeoJSON FeatureCollection in `hcs` (a "crs" member, since the coordinates
// are projected), one feature per blob with id i and properties id "b<i>" and height; the text
// depends only on the blobs.
std::string buildings_geojson(const std::vector<BuildingBlob>& blobs, const std::string& hcs);

}  // namespace r3dm
