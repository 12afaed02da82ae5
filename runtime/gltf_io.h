#pragma once
// glTF 2.0 models (.gltf with its buffers and images, or one .glb), read with tinygltf
// (Debian's libtinygltf-dev) into the same scene-graph shape osgDB gives for other formats.
#include <osg/Node>
#include <osg/ref_ptr>
#include <string>
#include <vector>

#include "runtime/result.h"

namespace r3dm {

// True for ".gltf" and ".glb" (any case).
bool is_gltf_path(const std::string& path);

// Reads the default scene (or every root node when none is set) of a glTF 2.0 file:
// - each node is an osg::MatrixTransform with its matrix or translation * rotation * scale,
//   named as the node; its mesh is an osg::Geode of one osg::Geometry per primitive
//   (triangles, strips and fans; points and lines are skipped);
// - POSITION, NORMAL and TEXCOORD_n (of the base colour texture) become vertex, normal and
//   texture-coordinate arrays; COLOR_0 times the material's baseColorFactor the colour array
//   (one overall colour without COLOR_0); the base colour texture an embedded Texture2D with the
//   sampler's wrap modes. glTF's texture origin (top-left) needs no flip: row 0 of the image is
//   the first row in memory, which is where OpenGL puts t = 0.
// - Coordinates are kept as written (glTF is +y up): the manifest's up_axis turns them.
// Every buffer and image the file names must lie, after following symlinks, in the file's own
// folder or below it; accessors are bounds-checked, indices checked against the vertex count.
// Errors name the file.
// `files_read`, when set, gets the real path of every external buffer and image read.
Result<osg::ref_ptr<osg::Node>> read_gltf(const std::string& path,
                                          std::vector<std::string>* files_read = nullptr);

// The same for GLB bytes in memory (fuzzing, tests); `name` names them in errors. Nothing
// outside the bytes is read: a buffer or image given by a file URI is an error.
Result<osg::ref_ptr<osg::Node>> read_glb_memory(const std::string& bytes, const std::string& name);

}  // namespace r3dm
