#include "runtime/tile_io.h"

#include <algorithm>
#include <cctype>
#include <cfloat>
#include <cmath>
#include <limits>
#include <mutex>
#include <osg/Geode>
#include <osg/Geometry>
#include <osg/Image>
#include <osg/PagedLOD>
#include <osg/ProxyNode>
#include <osg/Texture2D>
#include <osg/TriangleIndexFunctor>
#include <osgDB/ReadFile>
#include <osgDB/Registry>
#include <osgDB/WriteFile>
#include <sstream>
#include <stdexcept>
#include <streambuf>

#include "runtime/alloc_guard.h"
#include "runtime/bounded_read.h"
#include "runtime/kernels/tin_check.h"
#include "runtime/safe_write.h"

namespace r3dm {

namespace fs = std::filesystem;

namespace {
// osg::make_ref arrived after OSG 3.6.
template <typename T, typename... A>
osg::ref_ptr<T> make(A&&... a) {
  return osg::ref_ptr<T>(new T(std::forward<A>(a)...));
}
}  // namespace

Box3 TileMesh::bounds() const {
  Box3 b;
  b.min = {DBL_MAX, DBL_MAX, DBL_MAX};
  b.max = {-DBL_MAX, -DBL_MAX, -DBL_MAX};
  for (size_t i = 0; i + 2 < xyz.size(); i += 3)
    for (int k = 0; k < 3; ++k) {
      b.min[k] = std::min(b.min[k], double(xyz[i + k]));
      b.max[k] = std::max(b.max[k], double(xyz[i + k]));
    }
  if (xyz.empty()) b = Box3{};
  return b;
}

osg::ref_ptr<osg::MatrixTransform> make_tile_transform(const TileMesh& m) {
  auto geom = make<osg::Geometry>();
  geom->setName(kTerrainGeometryName);
  auto v = make<osg::Vec3Array>(unsigned(m.vertex_count()));
  for (size_t i = 0; i < m.vertex_count(); ++i)
    (*v)[i].set(m.xyz[3 * i], m.xyz[3 * i + 1], m.xyz[3 * i + 2]);
  geom->setVertexArray(v);
  if (!m.uv.empty()) {
    auto t = make<osg::Vec2Array>(unsigned(m.vertex_count()));
    for (size_t i = 0; i < m.vertex_count(); ++i) (*t)[i].set(m.uv[2 * i], m.uv[2 * i + 1]);
    geom->setTexCoordArray(0, t, osg::Array::BIND_PER_VERTEX);
  }
  auto colors = make<osg::Vec4Array>(1);
  (*colors)[0].set(1, 1, 1, 1);
  geom->setColorArray(colors, osg::Array::BIND_OVERALL);
  auto de = make<osg::DrawElementsUInt>(GL_TRIANGLES, m.indices.begin(), m.indices.end());
  geom->addPrimitiveSet(de);

  osg::StateSet* ss = geom->getOrCreateStateSet();
  ss->setMode(GL_LIGHTING, osg::StateAttribute::OFF);
  if (m.texture_size > 0) {
    auto img = make<osg::Image>();
    img->allocateImage(m.texture_size, m.texture_size, 1, GL_RGB, GL_UNSIGNED_BYTE);
    std::copy(m.rgb.begin(), m.rgb.end(), img->data());
    img->setInternalTextureFormat(GL_RGB8);
    img->setFileName(m.key.name() + ".rgb");
    auto tex = make<osg::Texture2D>(img);
    tex->setWrap(osg::Texture::WRAP_S, osg::Texture::CLAMP_TO_EDGE);
    tex->setWrap(osg::Texture::WRAP_T, osg::Texture::CLAMP_TO_EDGE);
    tex->setFilter(osg::Texture::MIN_FILTER, osg::Texture::LINEAR_MIPMAP_LINEAR);
    tex->setFilter(osg::Texture::MAG_FILTER, osg::Texture::LINEAR);
    ss->setTextureAttributeAndModes(0, tex, osg::StateAttribute::ON);
  }
  auto geode = make<osg::Geode>();
  geode->addDrawable(geom);
  auto mt = make<osg::MatrixTransform>();
  mt->setName(m.key.name());
  mt->setMatrix(osg::Matrixd::translate(m.anchor[0], m.anchor[1], m.anchor[2]));
  mt->addChild(geode);
  return mt;
}

osg::ref_ptr<osg::Node> make_tile_file(const TileFileLayout& l) {
  auto plod = make<osg::PagedLOD>();
  plod->setCenterMode(osg::LOD::USER_DEFINED_CENTER);
  plod->setCenter(osg::Vec3d(l.center[0], l.center[1], l.center[2]));
  plod->setRadius(float(l.radius));
  const float range = float(kLodRangeFactor * l.radius);
  plod->addChild(l.own.get(), range, FLT_MAX);
  if (!l.leaves.empty()) {
    auto g = make<osg::Group>();
    for (const auto& t : l.leaves) g->addChild(t.get());
    plod->addChild(g.get(), 0.0f, range);
  }
  unsigned i = 1;
  for (const std::string& f : l.child_files) {
    plod->setFileName(i, f);
    plod->setRange(i, 0.0f, range);
    ++i;
  }
  return plod;
}

namespace {

// osgDB loads plugins and serializer wrappers lazily, and that loading is not thread-safe:
// two workers meeting .osgb at once can each fail to find the plugin. Load everything a tile
// file needs once, by writing and reading a complete sample tile in memory.
void preload_plugins() {
  static std::once_flag once;
  std::call_once(once, [] {
    TileMesh m;
    m.key = {1, 0, 0};
    m.xyz = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    m.uv = {0, 0, 1, 0, 0, 1};
    m.indices = {0, 1, 2};
    m.texture_size = 8;
    m.rgb.assign(8 * 8 * 3, 128);
    TileFileLayout l;
    l.key = m.key;
    l.own = make_tile_transform(m);
    l.leaves.push_back(make_tile_transform(m));
    l.child_files.push_back("x.osgb");
    l.radius = 1;
    osg::ref_ptr<osg::Node> n = make_tile_file(l);
    for (const char* ext : {"osgb", "ive", "osgt"}) {
      osgDB::ReaderWriter* rw = osgDB::Registry::instance()->getReaderWriterForExtension(ext);
      if (!rw) continue;
      std::stringstream ss;
      auto opt = osg::ref_ptr<osgDB::Options>(new osgDB::Options("WriteImageHint=IncludeData"));
      rw->writeNode(*n, ss, opt.get());
      ss.seekg(0);
      rw->readNode(ss, opt.get());
    }
  });
}

osg::ref_ptr<osgDB::Options> write_options_for(const std::string& ext) {
  auto opt = make<osgDB::Options>();
  if (ext == "osgb" || ext == "osgt") opt->setOptionString("WriteImageHint=IncludeData");
  if (ext == "osgt") opt->setPluginStringData("fileType", "Ascii");
  if (ext == "osgb") opt->setPluginStringData("fileType", "Binary");
  return opt;
}

// What makes a written file depend on where it was read from or written to: a PagedLOD's or
// ProxyNode's DatabasePath (osgDB fills it with the folder a file was read from, and a pager
// resolves children as DatabasePath + file name), and image file names with folders in them.
// Cleared, so that children resolve against the written file's own folder.
struct LocationScrubber : osg::NodeVisitor {
  LocationScrubber() : osg::NodeVisitor(TRAVERSE_ALL_CHILDREN) {}
  void apply(osg::PagedLOD& p) override {
    p.setDatabasePath("");
    traverse(p);
  }
  void apply(osg::ProxyNode& p) override {
    p.setDatabasePath("");
    traverse(p);
  }
  void apply(osg::Node& n) override {
    scrub(n.getStateSet());
    traverse(n);
  }
  void apply(osg::Geode& g) override {
    scrub(g.getStateSet());
    for (unsigned i = 0; i < g.getNumDrawables(); ++i) scrub(g.getDrawable(i)->getStateSet());
    traverse(g);
  }
  void scrub(osg::StateSet* ss) {
    if (!ss) return;
    for (unsigned u = 0; u < ss->getTextureAttributeList().size(); ++u) {
      auto* tex =
          dynamic_cast<osg::Texture*>(ss->getTextureAttribute(u, osg::StateAttribute::TEXTURE));
      if (!tex) continue;
      for (unsigned i = 0; i < tex->getNumImages(); ++i)
        if (osg::Image* img = tex->getImage(i))
          img->setFileName(fs::path(img->getFileName()).filename().string());
    }
  }
};

// A file's bytes as a stream that gives up when read past its end again and again: OSG's binary
// reader does not stop at the end of a corrupt stream (a garbage count makes it loop, reading
// nothing, for minutes); an exception out of the stream buffer makes the istream rethrow it
// (badbit is in its exception mask) and ends the parse.
class BoundedBuf : public std::streambuf {
 public:
  explicit BoundedBuf(std::string& bytes) {
    char* b = bytes.data();
    setg(b, b, b + bytes.size());
  }

 protected:
  int_type underflow() override {
    if (gptr() < egptr()) return traits_type::to_int_type(*gptr());
    if (++past_end_ > 64) throw std::runtime_error("read past the end of the file");
    return traits_type::eof();
  }
  pos_type seekoff(off_type off, std::ios_base::seekdir dir, std::ios_base::openmode) override {
    const off_type base = dir == std::ios_base::beg   ? 0
                          : dir == std::ios_base::cur ? gptr() - eback()
                                                      : egptr() - eback();
    return seekpos(pos_type(base + off), std::ios_base::in);
  }
  pos_type seekpos(pos_type pos, std::ios_base::openmode) override {
    if (off_type(pos) < 0 || off_type(pos) > egptr() - eback()) return pos_type(off_type(-1));
    setg(eback(), eback() + off_type(pos), egptr());
    return pos;
  }

 private:
  int past_end_ = 0;
};

std::string extension_of(const fs::path& file) {
  std::string ext = file.extension().string();
  if (!ext.empty()) ext.erase(0, 1);
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}
}  // namespace

Result<std::string> serialize_node(osg::Node& node, const std::string& ext) {
  preload_plugins();
  LocationScrubber scrub;
  node.accept(scrub);
  osgDB::ReaderWriter* rw = osgDB::Registry::instance()->getReaderWriterForExtension(ext);
  if (!rw) return Status::error("no osgDB plugin writes ." + ext);
  std::ostringstream out(std::ios::out | std::ios::binary);
  out.imbue(std::locale::classic());
  out.precision(9);  // .osgt: every float exactly (9 significant digits round-trip a float)
  osgDB::ReaderWriter::WriteResult r = rw->writeNode(node, out, write_options_for(ext).get());
  if (!r.success() || !out)
    return Status::error("osgDB cannot write ." + ext +
                         (r.message().empty() ? "" : " (" + r.message() + ")"));
  return out.str();
}

Status write_node(osg::Node& node, const fs::path& file) {
  auto bytes = serialize_node(node, extension_of(file));
  if (!bytes.ok()) return Status::error(file.string() + ": " + bytes.status().message());
  return write_file_atomic(file, *bytes);
}

Result<osg::ref_ptr<osg::Node>> parse_node(std::string& bytes, const fs::path& file,
                                           osgDB::Options* options) {
  preload_plugins();
  osgDB::ReaderWriter* rw =
      osgDB::Registry::instance()->getReaderWriterForExtension(extension_of(file));
  if (!rw) return Status::input_error(file.string() + ": no osgDB plugin reads this format");
  // From memory, with the file's folder as the database path (as osgDB's own file reading
  // does): its size bounds what it holds.
  osg::ref_ptr<osgDB::Options> opt = options ? options : new osgDB::Options;
  opt->getDatabasePathList().push_front(file.parent_path().string());
  osgDB::ReaderWriter::ReadResult r;
  try {
    AllocationBudget budget(parse_budget(bytes.size()));
    BoundedBuf buf(bytes);
    std::istream in(&buf);
    in.exceptions(std::ios::badbit | std::ios::failbit);
    r = rw->readNode(in, opt.get());
  } catch (const std::bad_alloc&) {
    return Status::input_error(file.string() + ": corrupt file (an array size beyond memory)");
  } catch (const std::exception& e) {
    return Status::input_error(file.string() + ": corrupt file (" + e.what() + ")");
  }
  if (!r.validNode())
    return Status::input_error(file.string() + ": osgDB cannot read it as ." + extension_of(file) +
                               (r.message().empty() ? std::string() : " (" + r.message() + ")"));
  return osg::ref_ptr<osg::Node>(r.getNode());
}

Result<osg::ref_ptr<osg::Node>> read_node(const fs::path& file) {
  auto bytes = read_file_bounded(file, kMaxTileFileBytes);
  if (!bytes.ok()) return bytes.status();
  auto node = parse_node(*bytes, file, nullptr);
  if (!node.ok()) return node.status();
  if (Status s = check_geometries(**node, bytes->size()); !s.ok())
    return Status::input_error(file.string() + ": " + s.message());
  return node;
}

namespace {
class TransformCollector : public osg::NodeVisitor {
 public:
  TransformCollector() : osg::NodeVisitor(TRAVERSE_ALL_CHILDREN) {}
  void apply(osg::MatrixTransform& t) override {
    found.push_back(&t);
    traverse(t);
  }
  std::vector<osg::MatrixTransform*> found;
};

struct TriangleCounter {
  size_t n = 0;
  void operator()(unsigned, unsigned, unsigned) { ++n; }
};

class MeshCounter : public osg::NodeVisitor {
 public:
  MeshCounter() : osg::NodeVisitor(TRAVERSE_ALL_CHILDREN) {}
  void apply(osg::Geometry& g) override {
    ++counts.geometries;
    if (g.getVertexArray()) counts.vertices += g.getVertexArray()->getNumElements();
    osg::TriangleIndexFunctor<TriangleCounter> f;
    g.accept(f);
    counts.triangles += f.n;
  }
  MeshCounts counts;
};

struct IndexCollector {
  std::vector<uint32_t>* out = nullptr;
  void operator()(unsigned a, unsigned b, unsigned c) {
    out->push_back(a);
    out->push_back(b);
    out->push_back(c);
  }
};
}  // namespace

std::vector<uint32_t> triangle_indices(const osg::Geometry& g) {
  std::vector<uint32_t> out;
  osg::TriangleIndexFunctor<IndexCollector> f;
  f.out = &out;
  const_cast<osg::Geometry&>(g).accept(f);
  return out;
}

Box3 geometry_bounds(osg::Node& node) {
  struct V : osg::NodeVisitor {
    V() : osg::NodeVisitor(TRAVERSE_ALL_CHILDREN) {}
    void apply(osg::Geometry& g) override {
      if (const auto* v = dynamic_cast<const osg::Vec3Array*>(g.getVertexArray()))
        for (const osg::Vec3& p : *v)
          for (size_t k = 0; k < 3; ++k)
            b.min[k] = std::min(b.min[k], double(p[int(k)])),
            b.max[k] = std::max(b.max[k], double(p[int(k)]));
    }
    Box3 b{{DBL_MAX, DBL_MAX, DBL_MAX}, {-DBL_MAX, -DBL_MAX, -DBL_MAX}};
  } v;
  node.accept(v);
  return v.b;
}

std::vector<osg::MatrixTransform*> find_transforms_all(osg::Node* root) {
  TransformCollector c;
  if (root) root->accept(c);
  return c.found;
}

std::map<std::string, osg::MatrixTransform*> find_transforms(osg::Node* root) {
  std::map<std::string, osg::MatrixTransform*> m;
  for (osg::MatrixTransform* t : find_transforms_all(root)) m.emplace(t->getName(), t);
  return m;
}

MeshCounts count_meshes(osg::Node* root) {
  MeshCounter c;
  if (root) root->accept(c);
  return c.counts;
}

Result<TileMesh> read_tile_mesh(const osg::MatrixTransform& t) {
  const std::string where = "transform '" + t.getName() + "'";
  auto key = TileKey::parse(t.getName());
  if (!key) return Status::error(where + ": name is not map_L_X_Y");
  if (t.getNumChildren() != 1 || !t.getChild(0)->asGeode())
    return Status::error(where + ": must have exactly one child, a Geode (has " +
                         std::to_string(t.getNumChildren()) + " children)");
  const osg::Geode* geode = t.getChild(0)->asGeode();
  const osg::Geometry* geom = nullptr;
  for (unsigned i = 0; i < geode->getNumDrawables(); ++i) {
    const osg::Geometry* g = geode->getDrawable(i)->asGeometry();
    if (!g) continue;
    if (g->getName() == kTerrainGeometryName) {
      geom = g;
      break;
    }
    if (!geom) geom = g;
  }
  if (!geom) return Status::error(where + ": its Geode holds no Geometry");
  const auto* v = dynamic_cast<const osg::Vec3Array*>(geom->getVertexArray());
  if (!v) return Status::error(where + ": terrain vertices are not a float Vec3Array");
  TileMesh m;
  m.key = *key;
  const osg::Vec3d a = t.getMatrix().getTrans();
  m.anchor = {a.x(), a.y(), a.z()};
  m.xyz.reserve(v->size() * 3);
  for (const osg::Vec3& p : *v) m.xyz.insert(m.xyz.end(), {p.x(), p.y(), p.z()});
  if (const auto* uv = dynamic_cast<const osg::Vec2Array*>(geom->getTexCoordArray(0))) {
    for (const osg::Vec2& q : *uv) m.uv.insert(m.uv.end(), {q.x(), q.y()});
  }
  m.indices = triangle_indices(*geom);
  for (uint32_t i : m.indices)
    if (i >= v->size()) return Status::error(where + ": triangle index out of range");
  if (auto p = tin_problem(m.xyz, m.indices)) return Status::error(where + ": " + *p);
  return m;
}

}  // namespace r3dm
