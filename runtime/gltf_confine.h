#pragma once
// tinygltf's file callbacks for runtime/gltf_io.cc: reads confined to the model's folder, and
// clearer reasons for the URIs that cannot name a file there. (Header-only: its one user.)
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "runtime/fsutil.h"
#include "runtime/input_file.h"

namespace r3dm {

// tinygltf's file access, confined to the model's folder. tinygltf's own FileExists opens the
// file to see whether it is there, which blocks forever on a FIFO: existence is a stat here, and
// the read goes through read_input_file (a regular file within the model size limit).
struct GltfConfine {
  std::filesystem::path root;            // real path of the model's folder
  std::vector<std::string>* read_files;  // when set: the real path of each file read
  static bool exists(const std::string& file, void*) {
    std::error_code ec;
    return std::filesystem::exists(std::filesystem::symlink_status(file, ec)) && !ec;
  }
  static bool read(std::vector<unsigned char>* out, std::string* err, const std::string& file,
                   void* self) {
    const std::filesystem::path& root = static_cast<GltfConfine*>(self)->root;
    const std::filesystem::path real = real_path(file);
    if (!is_inside(real, root)) {
      if (err)
        *err += file + ": resolves to " + real.string() +
                ", which is not inside the model's folder " + root.string() + "\n";
      return false;
    }
    auto bytes = read_input_file(real.string(), InputKind::kModel);
    if (!bytes.ok()) {
      if (err) *err += bytes.status().message() + "\n";
      return false;
    }
    out->assign(bytes->begin(), bytes->end());
    if (auto* r = static_cast<GltfConfine*>(self)->read_files) r->push_back(real.string());
    return true;
  }
};

// A clearer reason than tinygltf's "File not found : URI" for URIs that cannot name a file beside
// the model: absolute paths and URLs.
inline std::string explain_gltf_uri_errors(const std::string& err) {
  std::string out;
  std::istringstream in(err);
  for (std::string l; std::getline(in, l);) {
    const std::string kNotFound = "File not found : ";
    if (l.rfind(kNotFound, 0) == 0) {
      const std::string uri = l.substr(kNotFound.size());
      const size_t colon = uri.find(':');
      const bool scheme =
          colon != std::string::npos && colon > 1 && uri.find('/') > colon;  // "http:", "file:"
      if (!uri.empty() && uri[0] == '/')
        l = "uri '" + uri +
            "' is an absolute path: buffers and images are read only by a relative URI, inside "
            "the model's folder";
      else if (scheme)
        l = "uri '" + uri +
            "' is a URL: buffers and images are read only from files beside "
            "the model (a relative URI) or from data: URIs";
      else
        l = "uri '" + uri + "': no such file beside the model";
    }
    out += (out.empty() ? "" : "; ") + l;
  }
  return out;
}

}  // namespace r3dm
