#include "runtime/kernels/tin_check.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "runtime/bounds.h"

namespace r3dm {
namespace {

// How far (metres) a triangle's third corner may lie on the wrong side of its other two, as
// float storage of a sliver leaves it, before the triangle counts as clockwise.
constexpr double kFlipHeight = 1e-4;

}  // namespace

std::optional<std::string> tin_problem(const std::vector<float>& xyz,
                                       std::vector<uint32_t>& indices) {
  size_t kept = 0;
  for (size_t i = 0; i + 2 < indices.size(); i += 3) {
    const uint32_t a = indices[i], b = indices[i + 1], c = indices[i + 2];
    if (a == b || b == c || a == c) continue;
    indices[kept++] = a, indices[kept++] = b, indices[kept++] = c;
  }
  indices.resize(kept);
  auto x = [&](uint32_t v) { return double(xyz[3 * size_t(v)]); };
  auto y = [&](uint32_t v) { return double(xyz[3 * size_t(v) + 1]); };
  double area = 0;
  for (size_t i = 0; i < indices.size(); i += 3) {
    const uint32_t a = indices[i], b = indices[i + 1], c = indices[i + 2];
    const double twice = (x(b) - x(a)) * (y(c) - y(a)) - (y(b) - y(a)) * (x(c) - x(a));
    // (A sliver whose float corners round it over by less than kFlipHeight is not folded: edited
    // TINs, ours included, keep such slivers, whose exact corners were counter-clockwise.)
    const double longest =
        std::max({std::hypot(x(b) - x(a), y(b) - y(a)), std::hypot(x(c) - x(b), y(c) - y(b)),
                  std::hypot(x(a) - x(c), y(a) - y(c))});
    if (twice < -kFlipHeight * longest)
      return "triangle " + std::to_string(i / 3) +
             " is clockwise seen from above (a folded or flipped TIN, or triangles drawn with "
             "another primitive mode)";
    area += 0.5 * twice;
  }
  // Each directed edge once: half-edges bucketed by their first vertex (a counting sort, linear
  // in the triangles; a vertex has a handful of them).
  const size_t n = xyz.size() / 3;
  std::vector<uint32_t> start(n + 1, 0), to(indices.size());
  for (size_t e = 0; e < indices.size(); ++e) ++start[indices[e] + 1];
  for (size_t v = 0; v < n; ++v) start[v + 1] += start[v];
  std::vector<uint32_t> fill(start.begin(), start.end() - 1);
  for (size_t e = 0; e < indices.size(); ++e)
    to[fill[indices[e]]++] = indices[e % 3 == 2 ? e - 2 : e + 1];
  const std::string twice =
      "two triangles share an edge in the same direction (more than two at one edge, or "
      "folded): not a TIN";
  for (size_t v = 0; v < n; ++v) {
    const auto first = to.begin() + start[v], last = to.begin() + start[v + 1];
    if (last - first > 16) {  // (a hostile fan: sorted, not compared pair by pair)
      std::sort(first, last);
      if (std::adjacent_find(first, last) != last) return twice;
      continue;
    }
    for (auto i = first; i < last; ++i)
      for (auto j = first; j < i; ++j)
        if (*i == *j) return twice;
  }
  Bounds2 b;
  for (uint32_t v : indices) b.add(x(v), y(v));
  const double box = b.empty() ? 0 : (b.max[0] - b.min[0]) * (b.max[1] - b.min[1]);
  if (area > box * (1 + 1e-5) + 1e-6)
    return "the triangles cover more than their bounding box (" + std::to_string(area) + " m² in " +
           std::to_string(box) + " m²): they overlap, not a TIN";
  return std::nullopt;
}

}  // namespace r3dm
