#pragma once
// A check of PLY headers before osgdb_ply reads them: the plugin allocates and reads as many
// elements as the header claims, so a header claiming more elements than the file can hold
// crashes the process. Element counts must fit in the bytes after the header.
#include <string>

#include "runtime/result.h"

namespace r3dm {

// Ok, or an error "path:line: message" for a malformed header or an impossible element count.
Status check_ply_file(const std::string& path);

}  // namespace r3dm
