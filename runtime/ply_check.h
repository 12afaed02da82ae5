#pragma once
// A check of whole PLY files before osgdb_ply reads them. The plugin trusts the file: it reads
// as many elements and list items as the file claims, indexes its vertices with face indices as
// written (and smooths normals over them inside the plugin), and misreads lines of ASCII bodies
// that hold fewer words than the header says, so a hostile file crashes the process before
// r3dm-edit sees any geometry. This reads the header and the whole body (ascii,
// binary_little_endian, binary_big_endian) the way the plugin will and refuses:
//   - a malformed header: no 'ply' / 'format' / 'end_header', an unknown keyword, format or
//     property type (only the types the plugin knows), a property outside an element, an element
//     declared twice, a list whose count or face index type is not an integer, a 'vertex'
//     without x, y and z, an element other than vertex and face before them (the plugin skips
//     other elements without reading them, so anything after would be misread);
//   - element counts over 2^31 - 1 or over what the bytes after the header can hold, lists of
//     more than kMaxPlyListItems items, a body that ends early, ASCII entries that are not one
//     line each with exactly the words they need, lines over 4094 bytes;
//   - face indices (face 'vertex_indices' / 'vertex_index') outside [0, vertex count);
//   - vertex values that are not finite or beyond the range of a float (the plugin stores
//     floats), integers outside their type.
#include <cstddef>
#include <string>

#include "runtime/result.h"

namespace r3dm {

// Most items one list property may hold (the plugin keeps only faces of 3 or 4 corners).
inline constexpr size_t kMaxPlyListItems = 65536;

// Checks the bytes of a PLY file; errors read "name:LINE: message" for the header and ASCII
// bodies, "name: byte N: message" for binary bodies.
Status check_ply_text(const std::string& bytes, const std::string& name);

// Reads `path` as a model input (runtime/input_file.h: a regular file within the model size
// limit) and checks it as above.
Status check_ply_file(const std::string& path);

}  // namespace r3dm
