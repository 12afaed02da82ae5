#pragma once
// A check of Wavefront OBJ files before osgdb_obj reads them: the plugin trusts face indices
// (an index past the vertex list crashes the process) and opens material and texture files
// wherever they point. This reads the OBJ and its mtllib files as text and refuses:
//   - face, line and point indices that are 0, non-integers, or outside the vertices (texture
//     coordinates, normals) defined so far, counting negative indices from the end;
//   - vertices that are not finite numbers or beyond the range of a float (the plugin keeps
//     floats), vertex coordinates beyond kMaxModelCoordinate (model_io.h), faces with fewer
//     than 3 corners;
//   - mtllib files and their texture maps (map_Kd, bump, ...) that do not exist or resolve, after
//     symlinks, outside `root` (when root is set), and mtllib files that are not regular files or
//     too big. Texture maps resolve against the OBJ's folder, as osgdb_obj looks for them.
#include <filesystem>
#include <string>
#include <vector>

#include "runtime/result.h"

namespace r3dm {

struct ObjCheckOptions {
  std::filesystem::path root;  // real path every referenced file must stay inside; empty: any
  // When set: gets the real path of every material library and texture the OBJ refers to.
  std::vector<std::filesystem::path>* referenced = nullptr;
};

// Where a problem is: the file (the OBJ or one of its material files), 1-based line and column.
struct ObjProblem {
  std::string file;
  int line = 0;
  int col = 0;
  std::string message;
};

// Checks OBJ text read from `name` (references resolve against `dir`). Ok, or an error
// "name:line:col: message" (and `where`, when given, filled in).
Status check_obj_text(const std::string& text, const std::string& name,
                      const std::filesystem::path& dir, const ObjCheckOptions& options,
                      ObjProblem* where = nullptr);

// Reads `path` as a model input (runtime/input_file.h) and checks it as above.
Status check_obj_file(const std::string& path, const ObjCheckOptions& options,
                      ObjProblem* where = nullptr);

}  // namespace r3dm
