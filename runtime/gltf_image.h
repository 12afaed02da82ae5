#pragma once
// Images of glTF models, decoded by r3dm-edit rather than inside tinygltf: tinygltf 2.7 hands
// stb_image an image's bufferView without checking it against its buffer (a heap overflow on a
// hostile .glb, found by tests/fuzz/gltf_fuzz.cc), so it is given this loader instead.
#include <tiny_gltf.h>

#include <string>

namespace r3dm {

// tinygltf's LoadImageDataFunction: decodes the PNG or JPEG bytes of an image given by a URI
// (data URI or confined file) through osgDB's image plugins; an image in a bufferView is left
// for gltf_decode_buffer_images. Decoded images are 8-bit RGB or RGBA, row 0 the top row.
bool gltf_load_image(tinygltf::Image* image, int index, std::string* err, std::string* warn,
                     int req_width, int req_height, const unsigned char* bytes, int size,
                     void* user);

// Decodes every image stored in a bufferView, after checking the view lies inside its buffer.
// False with a message on the first that does not, or does not decode.
bool gltf_decode_buffer_images(tinygltf::Model& model, std::string& err);

}  // namespace r3dm
