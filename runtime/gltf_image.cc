#include "runtime/gltf_image.h"

#include <cstring>
#include <osg/Image>
#include <osgDB/Registry>
#include <sstream>

namespace r3dm {

namespace {

// (`label` names the image in messages: its index, and its file where it has one.)
bool decode(const unsigned char* bytes, size_t size, const std::string& label, tinygltf::Image& out,
            std::string& err) {
  const char* ext = nullptr;
  if (size >= 8 && std::memcmp(bytes, "\x89PNG", 4) == 0)
    ext = "png";
  else if (size >= 3 && bytes[0] == 0xFF && bytes[1] == 0xD8)
    ext = "jpeg";
  if (!ext) {
    err += "image " + label + " is neither PNG nor JPEG\n";
    return false;
  }
  osgDB::ReaderWriter* rw = osgDB::Registry::instance()->getReaderWriterForExtension(ext);
  if (!rw) {
    err += std::string("no osgDB plugin decodes ") + ext + " images\n";
    return false;
  }
  std::istringstream in(std::string(reinterpret_cast<const char*>(bytes), size));
  osgDB::ReaderWriter::ReadResult r = rw->readImage(in);
  osg::ref_ptr<osg::Image> img = r.getImage();
  if (!img || img->s() <= 0 || img->t() <= 0 || img->r() != 1 ||
      img->getDataType() != GL_UNSIGNED_BYTE) {
    err += "image " + label + " does not decode as an 8-bit PNG or JPEG\n";
    return false;
  }
  int comps = 0;
  switch (img->getPixelFormat()) {
    case GL_LUMINANCE:
      comps = 1;
      break;
    case GL_LUMINANCE_ALPHA:
      comps = 2;
      break;
    case GL_RGB:
      comps = 3;
      break;
    case GL_RGBA:
      comps = 4;
      break;
    default:
      err += "image " + label + " has an unsupported pixel format\n";
      return false;
  }
  img->flipVertical();  // osgDB puts the bottom row first; glTF's texture origin is the top
  const size_t w = size_t(img->s()), h = size_t(img->t()), oc = comps == 1 || comps == 3 ? 3 : 4;
  out.width = int(w);
  out.height = int(h);
  out.component = int(oc);
  out.bits = 8;
  out.pixel_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
  out.image.resize(w * h * oc);
  for (size_t y = 0; y < h; ++y) {
    const unsigned char* row = img->data(0, unsigned(y));
    for (size_t x = 0; x < w; ++x) {
      const unsigned char* p = row + x * size_t(comps);
      unsigned char* q = &out.image[(y * w + x) * oc];
      const bool grey = comps <= 2;
      q[0] = p[0];
      q[1] = grey ? p[0] : p[1];
      q[2] = grey ? p[0] : p[2];
      if (oc == 4) q[3] = comps == 2 ? p[1] : p[3];
    }
  }
  return true;
}

}  // namespace

bool gltf_load_image(tinygltf::Image* image, int index, std::string* err, std::string*, int, int,
                     const unsigned char* bytes, int size, void*) {
  if (image->bufferView >= 0) return true;  // its view is checked first: gltf_decode_buffer_images
  const std::string& uri = image->uri;
  const std::string label =
      std::to_string(index) + (uri.empty() || uri.size() > 200 || uri.rfind("data:", 0) == 0
                                   ? std::string()
                                   : " ('" + uri + "')");
  std::string e;
  const bool ok = size > 0 && decode(bytes, size_t(size), label, *image, e);
  if (!ok && err) *err += e.empty() ? "image " + label + " is empty\n" : e;
  return ok;
}

bool gltf_decode_buffer_images(tinygltf::Model& model, std::string& err) {
  for (size_t i = 0; i < model.images.size(); ++i) {
    tinygltf::Image& im = model.images[i];
    if (im.bufferView < 0 || !im.image.empty()) continue;
    if (size_t(im.bufferView) >= model.bufferViews.size()) {
      err = "image " + std::to_string(i) + " has no valid bufferView";
      return false;
    }
    const tinygltf::BufferView& bv = model.bufferViews[size_t(im.bufferView)];
    if (bv.buffer < 0 || size_t(bv.buffer) >= model.buffers.size()) {
      err = "image " + std::to_string(i) + ": bufferView without a valid buffer";
      return false;
    }
    const std::vector<unsigned char>& data = model.buffers[size_t(bv.buffer)].data;
    if (bv.byteOffset > data.size() || bv.byteLength > data.size() - bv.byteOffset ||
        bv.byteLength == 0) {
      err = "image " + std::to_string(i) + " lies outside its buffer";
      return false;
    }
    std::string e;
    if (!decode(data.data() + bv.byteOffset, bv.byteLength, std::to_string(i), im, e)) {
      err = e.substr(0, e.size() - 1);
      return false;
    }
  }
  return true;
}

}  // namespace r3dm
