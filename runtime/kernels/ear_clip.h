#pragma once
// Ear clipping of a vertex's link polygon: how thin_within (flat_merge.h) fills the hole a
// removed vertex leaves. Its own file for the size of it; no other user.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "runtime/kernels/geom2.h"

namespace r3dm {

// The largest polygon clip_ears takes.
inline constexpr size_t kMaxEarPolygon = 48;

// The length of a-b, as the fill and thin_within's checks both take it (the same bits either
// way round: a fill keeps each length it computed).
inline double edge_len(const P2& a, const P2& b) {
  const double dx = b[0] - a[0], dy = b[1] - a[1];
  return std::sqrt(dx * dx + dy * dy);
}

// A triangle by the positions of its corners in the link.
using PTri = std::array<uint32_t, 3>;

// Ear clipping of the polygon first[0 .. count) (positions into the link, `at` their coordinates
// relative to the removed vertex), best-shaped ear first (the lowest -area / (sum of squared
// sides), the first in polygon order among equals), appended to `out`; false when some ear would
// be thinner than min_height or pass within min_height of another polygon vertex.
// 3 <= count <= kMaxEarPolygon.
bool clip_ears(const std::vector<P2>& at, const uint32_t* first, size_t count, double min_height,
               std::vector<PTri>& out);

}  // namespace r3dm
