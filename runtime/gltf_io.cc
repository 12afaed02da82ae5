#include "runtime/gltf_io.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <osg/Geode>
#include <osg/Geometry>
#include <osg/Image>
#include <osg/MatrixTransform>
#include <osg/Texture2D>
#include <sstream>

#include "runtime/fsutil.h"
#include "runtime/gltf_confine.h"
#include "runtime/gltf_image.h"
#include "runtime/input_file.h"

namespace r3dm {

namespace fs = std::filesystem;

bool is_gltf_path(const std::string& path) {
  const std::string ext = lowercase_extension(path);
  return ext == ".gltf" || ext == ".glb";
}

namespace {

struct Reader {
  const tinygltf::Model& m;
  std::string file;
  std::string error;
  std::map<int, osg::ref_ptr<osg::Geode>> meshes;
  std::map<int, osg::ref_ptr<osg::Texture2D>> textures;
  size_t instances = 0;  // node instances made: a DAG that repeats nodes is bounded too

  bool fail(const std::string& what) {
    if (error.empty()) error = file + ": " + what;
    return false;
  }
  std::nullptr_t fail_null(const std::string& what) {
    fail(what);
    return nullptr;
  }

  // The accessor's elements as floats, `comps` per element (ints normalised where flagged).
  bool floats(int index, int comps, std::vector<float>& out, bool allow_fewer = false,
              int* got = nullptr) {
    if (index < 0 || size_t(index) >= m.accessors.size())
      return fail("accessor " + std::to_string(index) + " does not exist");
    const tinygltf::Accessor& a = m.accessors[size_t(index)];
    const int n = tinygltf::GetNumComponentsInType(uint32_t(a.type));
    if (n != comps && !(allow_fewer && n == comps - 1))
      return fail("accessor " + std::to_string(index) + " has " + std::to_string(n) +
                  " components, expected " + std::to_string(comps));
    if (got) *got = n;
    const uint8_t* base = nullptr;
    size_t stride = 0;
    if (!locate(a, n, base, stride)) return false;
    out.resize(a.count * size_t(n));
    for (size_t i = 0; i < a.count; ++i)
      for (int c = 0; c < n; ++c) {
        const uint8_t* p =
            base + i * stride +
            size_t(c) * size_t(tinygltf::GetComponentSizeInBytes(uint32_t(a.componentType)));
        out[i * size_t(n) + size_t(c)] = component(p, a.componentType, a.normalized);
      }
    return true;
  }

  bool indices(int index, size_t vertex_count, std::vector<uint32_t>& out) {
    if (index < 0 || size_t(index) >= m.accessors.size())
      return fail("index accessor " + std::to_string(index) + " does not exist");
    const tinygltf::Accessor& a = m.accessors[size_t(index)];
    if (a.type != TINYGLTF_TYPE_SCALAR)
      return fail("index accessor " + std::to_string(index) + " is not scalar");
    const uint8_t* base = nullptr;
    size_t stride = 0;
    if (!locate(a, 1, base, stride)) return false;
    out.resize(a.count);
    for (size_t i = 0; i < a.count; ++i) {
      const uint8_t* p = base + i * stride;
      uint32_t v = 0;
      switch (a.componentType) {
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
          v = *p;
          break;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
          uint16_t s;
          std::memcpy(&s, p, 2);
          v = s;
          break;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
          std::memcpy(&v, p, 4);
          break;
        default:
          return fail("index accessor " + std::to_string(index) +
                      " has a non-integer component type");
      }
      if (v >= vertex_count)
        return fail("index " + std::to_string(v) + " is out of range (" +
                    std::to_string(vertex_count) + " vertices)");
      out[i] = v;
    }
    return true;
  }

  // Start and stride of an accessor's data, after checking it lies inside its buffer.
  bool locate(const tinygltf::Accessor& a, int n, const uint8_t*& base, size_t& stride) {
    if (a.sparse.isSparse) return fail("sparse accessors are not read");
    if (a.bufferView < 0 || size_t(a.bufferView) >= m.bufferViews.size())
      return fail("accessor without a valid bufferView");
    const tinygltf::BufferView& bv = m.bufferViews[size_t(a.bufferView)];
    if (bv.buffer < 0 || size_t(bv.buffer) >= m.buffers.size())
      return fail("bufferView without a valid buffer");
    const std::vector<unsigned char>& data = m.buffers[size_t(bv.buffer)].data;
    const int csize = tinygltf::GetComponentSizeInBytes(uint32_t(a.componentType));
    if (csize <= 0) return fail("accessor with an unknown component type");
    const size_t elem = size_t(csize) * size_t(n);
    stride = bv.byteStride ? bv.byteStride : elem;
    if (a.count == 0) return fail("empty accessor");
    // Every comparison without overflow: the sizes come from the file.
    if (bv.byteOffset > data.size() || bv.byteLength > data.size() - bv.byteOffset ||
        a.byteOffset > bv.byteLength || stride < elem || stride > data.size() ||
        a.count > data.size() || stride * (a.count - 1) + elem > bv.byteLength - a.byteOffset)
      return fail("accessor data lies outside its buffer");
    const size_t start = bv.byteOffset + a.byteOffset;
    base = data.data() + start;
    return true;
  }

  static float component(const uint8_t* p, int type, bool normalized) {
    switch (type) {
      case TINYGLTF_COMPONENT_TYPE_FLOAT: {
        float f;
        std::memcpy(&f, p, 4);
        return f;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
        return normalized ? float(*p) / 255.0f : float(*p);
      case TINYGLTF_COMPONENT_TYPE_BYTE: {
        const float v = float(int8_t(*p));
        return normalized ? std::max(v / 127.0f, -1.0f) : v;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        uint16_t s;
        std::memcpy(&s, p, 2);
        return normalized ? float(s) / 65535.0f : float(s);
      }
      case TINYGLTF_COMPONENT_TYPE_SHORT: {
        int16_t s;
        std::memcpy(&s, p, 2);
        return normalized ? std::max(float(s) / 32767.0f, -1.0f) : float(s);
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
        uint32_t u;
        std::memcpy(&u, p, 4);
        return float(u);
      }
      default:
        return 0.0f;
    }
  }

  static osg::Texture::WrapMode wrap(int mode) {
    if (mode == TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE) return osg::Texture::CLAMP_TO_EDGE;
    if (mode == TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT) return osg::Texture::MIRROR;
    return osg::Texture::REPEAT;
  }

  osg::Texture2D* texture(int index) {
    if (auto it = textures.find(index); it != textures.end()) return it->second.get();
    if (index < 0 || size_t(index) >= m.textures.size())
      return fail_null("texture " + std::to_string(index) + " does not exist");
    const tinygltf::Texture& t = m.textures[size_t(index)];
    if (t.source < 0 || size_t(t.source) >= m.images.size())
      return fail_null("texture " + std::to_string(index) + " has no image");
    const tinygltf::Image& im = m.images[size_t(t.source)];
    if (im.image.empty())  // (tinygltf leaves an image it could not load empty, with a warning)
      return fail_null(
          "image " + std::to_string(t.source) +
          (im.uri.empty() || im.uri.size() > 200 ? std::string() : " ('" + im.uri + "')") +
          " was not loaded: its file is missing, empty or not a PNG/JPEG image");
    if (im.width <= 0 || im.height <= 0 || (im.component != 3 && im.component != 4) ||
        (im.bits != 8 && im.bits != 16))
      return fail_null("image " + std::to_string(t.source) + " is not 8- or 16-bit RGB(A)");
    const size_t texels = size_t(im.width) * size_t(im.height), comps = size_t(im.component),
                 bytes = size_t(im.bits / 8);
    if (im.image.size() < texels * comps * bytes)
      return fail_null("image " + std::to_string(t.source) + " is truncated");
    auto* data = new unsigned char[texels * comps];
    for (size_t i = 0; i < texels * comps; ++i)
      data[i] = im.image[i * bytes + bytes - 1];  // 16-bit: the high byte
    osg::ref_ptr<osg::Image> img = new osg::Image;
    const GLenum format = comps == 4 ? GL_RGBA : GL_RGB;
    img->setImage(im.width, im.height, 1, GLint(comps == 4 ? GL_RGBA8 : GL_RGB8), format,
                  GL_UNSIGNED_BYTE, data, osg::Image::USE_NEW_DELETE);
    img->setName(im.name);
    osg::ref_ptr<osg::Texture2D> tex = new osg::Texture2D(img.get());
    if (t.sampler >= 0 && size_t(t.sampler) < m.samplers.size()) {
      tex->setWrap(osg::Texture::WRAP_S, wrap(m.samplers[size_t(t.sampler)].wrapS));
      tex->setWrap(osg::Texture::WRAP_T, wrap(m.samplers[size_t(t.sampler)].wrapT));
    } else {
      tex->setWrap(osg::Texture::WRAP_S, osg::Texture::REPEAT);
      tex->setWrap(osg::Texture::WRAP_T, osg::Texture::REPEAT);
    }
    textures[index] = tex;
    return tex.get();
  }

  osg::ref_ptr<osg::Geometry> primitive(const tinygltf::Primitive& p);
  osg::Geode* mesh(int index);
  osg::ref_ptr<osg::Node> node(int index, int depth);
};

osg::ref_ptr<osg::Geometry> Reader::primitive(const tinygltf::Primitive& p) {
  GLenum mode;
  switch (p.mode) {
    case TINYGLTF_MODE_TRIANGLES:
      mode = GL_TRIANGLES;
      break;
    case TINYGLTF_MODE_TRIANGLE_STRIP:
      mode = GL_TRIANGLE_STRIP;
      break;
    case TINYGLTF_MODE_TRIANGLE_FAN:
      mode = GL_TRIANGLE_FAN;
      break;
    default:
      return nullptr;  // points and lines are not surfaces
  }
  auto pos = p.attributes.find("POSITION");
  if (pos == p.attributes.end()) return fail_null("a primitive has no POSITION");
  std::vector<float> xyz;
  if (!floats(pos->second, 3, xyz)) return nullptr;
  const size_t nv = xyz.size() / 3;
  osg::ref_ptr<osg::Geometry> g = new osg::Geometry;
  osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array(unsigned(nv));
  for (size_t i = 0; i < nv; ++i) (*v)[unsigned(i)].set(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
  g->setVertexArray(v.get());
  if (auto it = p.attributes.find("NORMAL"); it != p.attributes.end()) {
    std::vector<float> n;
    if (!floats(it->second, 3, n)) return nullptr;
    if (n.size() != xyz.size()) return fail_null("NORMAL and POSITION differ in count");
    osg::ref_ptr<osg::Vec3Array> na = new osg::Vec3Array(unsigned(nv));
    for (size_t i = 0; i < nv; ++i) (*na)[unsigned(i)].set(n[3 * i], n[3 * i + 1], n[3 * i + 2]);
    g->setNormalArray(na.get(), osg::Array::BIND_PER_VERTEX);
  }
  // Material: base colour factor and texture.
  std::array<double, 4> factor{1, 1, 1, 1};
  int tex_index = -1, tex_coord = 0;
  if (p.material >= 0 && size_t(p.material) < m.materials.size()) {
    const tinygltf::PbrMetallicRoughness& pbr =
        m.materials[size_t(p.material)].pbrMetallicRoughness;
    for (size_t i = 0; i < 4 && i < pbr.baseColorFactor.size(); ++i)
      factor[i] = pbr.baseColorFactor[i];
    tex_index = pbr.baseColorTexture.index;
    tex_coord = pbr.baseColorTexture.texCoord;
  }
  osg::ref_ptr<osg::Vec4Array> colors = new osg::Vec4Array;
  if (auto it = p.attributes.find("COLOR_0"); it != p.attributes.end()) {
    std::vector<float> c;
    int comps = 4;
    if (!floats(it->second, 4, c, true, &comps)) return nullptr;
    if (c.size() / size_t(comps) != nv) return fail_null("COLOR_0 and POSITION differ in count");
    for (size_t i = 0; i < nv; ++i) {
      const float* q = &c[i * size_t(comps)];
      colors->push_back(osg::Vec4(float(q[0] * factor[0]), float(q[1] * factor[1]),
                                  float(q[2] * factor[2]),
                                  float((comps == 4 ? q[3] : 1.0f) * factor[3])));
    }
    g->setColorArray(colors.get(), osg::Array::BIND_PER_VERTEX);
  } else {
    colors->push_back(
        osg::Vec4(float(factor[0]), float(factor[1]), float(factor[2]), float(factor[3])));
    g->setColorArray(colors.get(), osg::Array::BIND_OVERALL);
  }
  if (tex_index >= 0) {
    auto it = p.attributes.find("TEXCOORD_" + std::to_string(tex_coord));
    if (it == p.attributes.end())
      return fail_null("the base colour texture's TEXCOORD_" + std::to_string(tex_coord) +
                       " is missing");
    std::vector<float> uv;
    if (!floats(it->second, 2, uv)) return nullptr;
    if (uv.size() / 2 != nv) return fail_null("TEXCOORD and POSITION differ in count");
    osg::ref_ptr<osg::Vec2Array> ta = new osg::Vec2Array(unsigned(nv));
    for (size_t i = 0; i < nv; ++i) (*ta)[unsigned(i)].set(uv[2 * i], uv[2 * i + 1]);
    g->setTexCoordArray(0, ta.get(), osg::Array::BIND_PER_VERTEX);
    osg::Texture2D* t = texture(tex_index);
    if (!t) return nullptr;
    g->getOrCreateStateSet()->setTextureAttributeAndModes(0, t, osg::StateAttribute::ON);
  }
  if (p.indices >= 0) {
    std::vector<uint32_t> idx;
    if (!indices(p.indices, nv, idx)) return nullptr;
    g->addPrimitiveSet(new osg::DrawElementsUInt(mode, idx.begin(), idx.end()));
  } else {
    g->addPrimitiveSet(new osg::DrawArrays(mode, 0, GLsizei(nv)));
  }
  return g;
}

osg::Geode* Reader::mesh(int index) {
  if (auto it = meshes.find(index); it != meshes.end()) return it->second.get();
  if (index < 0 || size_t(index) >= m.meshes.size())
    return fail_null("mesh " + std::to_string(index) + " does not exist");
  const tinygltf::Mesh& me = m.meshes[size_t(index)];
  osg::ref_ptr<osg::Geode> geode = new osg::Geode;
  geode->setName(me.name);
  for (const tinygltf::Primitive& p : me.primitives) {
    osg::ref_ptr<osg::Geometry> g = primitive(p);
    if (!error.empty()) return nullptr;
    if (g) {
      g->setName(me.name);
      geode->addDrawable(g.get());
    }
  }
  meshes[index] = geode;
  return geode.get();
}

osg::ref_ptr<osg::Node> Reader::node(int index, int depth) {
  if (depth > 64) return fail_null("the node hierarchy is deeper than 64 levels (or has a cycle)");
  if (++instances > 100000) return fail_null("more than 100000 node instances");
  if (index < 0 || size_t(index) >= m.nodes.size())
    return fail_null("node " + std::to_string(index) + " does not exist");
  const tinygltf::Node& n = m.nodes[size_t(index)];
  osg::ref_ptr<osg::MatrixTransform> t = new osg::MatrixTransform;
  t->setName(n.name);
  if (n.matrix.size() == 16) {
    t->setMatrix(
        osg::Matrixd(n.matrix.data()));  // glTF's column-major array is OSG's row-vector layout
  } else {
    osg::Matrixd mat;
    if (n.scale.size() == 3) mat = osg::Matrixd::scale(n.scale[0], n.scale[1], n.scale[2]);
    if (n.rotation.size() == 4)
      mat = mat * osg::Matrixd::rotate(
                      osg::Quat(n.rotation[0], n.rotation[1], n.rotation[2], n.rotation[3]));
    if (n.translation.size() == 3)
      mat = mat * osg::Matrixd::translate(n.translation[0], n.translation[1], n.translation[2]);
    t->setMatrix(mat);
  }
  for (double v : std::vector<double>(t->getMatrix().ptr(), t->getMatrix().ptr() + 16))
    if (!std::isfinite(v))
      return fail_null("node " + std::to_string(index) + " has a non-finite transform");
  if (n.mesh >= 0) {
    osg::Geode* g = mesh(n.mesh);
    if (!g) return nullptr;
    t->addChild(g);
  }
  for (int c : n.children) {
    osg::ref_ptr<osg::Node> child = node(c, depth + 1);
    if (!child) return nullptr;
    t->addChild(child.get());
  }
  return t;
}

}  // namespace

namespace {

// The default scene (or every root node) of a loaded model as a Group; errors name `path`.
Result<osg::ref_ptr<osg::Node>> scene_of(const tinygltf::Model& model, const std::string& path) {
  Reader r{model, path, {}, {}, {}, 0};
  std::vector<int> roots;
  if (!model.scenes.empty()) {
    const size_t s = model.defaultScene >= 0 && size_t(model.defaultScene) < model.scenes.size()
                         ? size_t(model.defaultScene)
                         : 0;
    roots = model.scenes[s].nodes;
  } else {
    std::vector<bool> child(model.nodes.size(), false);
    for (const tinygltf::Node& n : model.nodes)
      for (int c : n.children)
        if (c >= 0 && size_t(c) < child.size()) child[size_t(c)] = true;
    for (size_t i = 0; i < model.nodes.size(); ++i)
      if (!child[i]) roots.push_back(int(i));
  }
  osg::ref_ptr<osg::Group> root = new osg::Group;
  for (int i : roots) {
    osg::ref_ptr<osg::Node> n = r.node(i, 0);
    if (!n) return Status::error(r.error);
    root->addChild(n.get());
  }
  if (root->getNumChildren() == 0) return Status::error(path + ": the glTF scene has no nodes");
  return osg::ref_ptr<osg::Node>(root.get());
}

}  // namespace

Result<osg::ref_ptr<osg::Node>> read_gltf(const std::string& path,
                                          std::vector<std::string>* files_read) {
  if (Status s = check_input_file(path, InputKind::kModel); !s.ok()) return s;
  std::vector<std::string> read;
  GltfConfine confine{real_path(path).parent_path(), &read};
  tinygltf::TinyGLTF loader;
  tinygltf::FsCallbacks cb{&GltfConfine::exists, &tinygltf::ExpandFilePath, &GltfConfine::read,
                           &tinygltf::WriteWholeFile, &confine};
  loader.SetFsCallbacks(cb);
  loader.SetImageLoader(&gltf_load_image, nullptr);
  // (An empty .glb makes tinygltf index its empty buffer, which throws.)
  std::error_code ec;
  if (fs::file_size(path, ec) == 0 && !ec)
    return Status::error(path + ": the file is empty (0 bytes), not a glTF 2.0 file");
  tinygltf::Model model;
  std::string err, warn;
  bool ok = false;
  try {
    ok = lowercase_extension(path) == ".glb" ? loader.LoadBinaryFromFile(&model, &err, &warn, path)
                                             : loader.LoadASCIIFromFile(&model, &err, &warn, path);
  } catch (const std::exception& e) {  // (a reader's defect on odd input: not a crash)
    ok = false, err = e.what();
  }
  if (!ok) {
    err = explain_gltf_uri_errors(err);
    return Status::error(path + ": not a readable glTF 2.0 file" +
                         (err.empty() ? std::string() : " (" + err + ")"));
  }
  if (std::string e; !gltf_decode_buffer_images(model, e)) return Status::error(path + ": " + e);
  if (files_read) {
    const std::string self = real_path(path).string();
    for (const std::string& f : read)
      if (f != self) files_read->push_back(f);
  }
  return scene_of(model, path);
}

Result<osg::ref_ptr<osg::Node>> read_glb_memory(const std::string& bytes, const std::string& name) {
  GltfConfine nowhere{fs::path("/nonexistent-r3dm-gltf-root"),
                      nullptr};  // no file outside the bytes is read
  tinygltf::TinyGLTF loader;
  tinygltf::FsCallbacks cb{&GltfConfine::exists, &tinygltf::ExpandFilePath, &GltfConfine::read,
                           &tinygltf::WriteWholeFile, &nowhere};
  loader.SetFsCallbacks(cb);
  loader.SetImageLoader(&gltf_load_image, nullptr);
  tinygltf::Model model;
  std::string err, warn;
  if (!loader.LoadBinaryFromMemory(&model, &err, &warn,
                                   reinterpret_cast<const unsigned char*>(bytes.data()),
                                   unsigned(std::min<size_t>(bytes.size(), 0xffffffffu)), "")) {
    while (!err.empty() && err.back() == '\n') err.pop_back();
    return Status::error(name + ": not a readable glTF 2.0 file" +
                         (err.empty() ? std::string() : " (" + err + ")"));
  }
  if (std::string e; !gltf_decode_buffer_images(model, e)) return Status::error(name + ": " + e);
  return scene_of(model, name);
}

}  // namespace r3dm
