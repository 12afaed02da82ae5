#pragma once
// Whether a tile's triangles form a TIN the kernels can edit: a source tile is input, and a
// tile that is valid OpenSceneGraph but not a height field over its square (triangles folded
// over each other, an edge shared by three triangles, a triangle list drawn as a strip) would
// otherwise send the triangulation's walks through adjacency that does not exist.
#include <optional>
#include <string>
#include <vector>

namespace r3dm {

// Checks `indices` (triangles over the vertices `xyz`, 3 floats each) and drops the triangles
// that name a vertex twice (a strip's stitching: no area, nothing drawn). Returns why the rest is
// not an editable TIN, or nullopt:
//  - a triangle is clockwise seen from above, by more than float rounding of a sliver (a folded
//    or flipped part; the kernels need counter-clockwise triangles);
//  - two triangles share an edge in the same direction, or more than two share an edge (not a
//    surface: folded, or drawn with the wrong primitive mode);
//  - the triangles' areas add up to more than the vertices' bounding box (they overlap).
// Zero-area triangles with three distinct corners are kept (a TIN may have slivers).
std::optional<std::string> tin_problem(const std::vector<float>& xyz,
                                       std::vector<uint32_t>& indices);

}  // namespace r3dm
