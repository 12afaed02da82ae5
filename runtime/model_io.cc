#include "runtime/model_io.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <new>
#include <osg/Geometry>
#include <osg/PagedLOD>
#include <osg/ProxyNode>
#include <osgDB/FileUtils>
#include <osgDB/ReadFile>

#include "runtime/alloc_guard.h"
#include "runtime/bounds.h"
#include "runtime/fsutil.h"
#include "runtime/gltf_io.h"
#include "runtime/input_file.h"
#include "runtime/obj_check.h"
#include "runtime/ply_check.h"
#include "runtime/tile_io.h"

namespace r3dm {

namespace fs = std::filesystem;

namespace {

// Where osgDB finds a file a model names: as given when absolute, else along the reader's
// database path list (osgdb_obj puts the OBJ's folder first) and then the model's own folder.
// Never the working folder or OSG_FILE_PATH, where osgDB's default search looks first: a model
// must read the same bytes wherever the build runs. Empty when it is in none of them.
class BesideModel : public osgDB::FindFileCallback {
 public:
  explicit BesideModel(fs::path dir) : dir_(std::move(dir)) {}
  std::string findDataFile(const std::string& file, const osgDB::Options* o,
                           osgDB::CaseSensitivity) override {
    std::error_code ec;
    const fs::path p(file);
    if (p.is_absolute()) return fs::exists(p, ec) ? file : std::string();
    std::vector<fs::path> dirs;
    if (o)
      for (const std::string& d : o->getDatabasePathList())
        if (!d.empty()) dirs.push_back(d);
    dirs.push_back(dir_);
    for (const fs::path& d : dirs)
      if (fs::exists(d / p, ec)) return (d / p).string();
    return {};
  }
  std::string findLibraryFile(const std::string& file, const osgDB::Options* o,
                              osgDB::CaseSensitivity cs) override {
    return osgDB::FindFileCallback::findLibraryFile(file, o, cs);  // (plugins: OSG's own)
  }

 private:
  fs::path dir_;
};

// Checks each file osgDB is asked to open on behalf of one model; the first refusal is kept so
// read_model can report it instead of the plugin's vaguer failure.
class ContainedReads : public osgDB::ReadFileCallback {
 public:
  using ReadResult = osgDB::ReaderWriter::ReadResult;
  ContainedReads(fs::path root, std::string top) : root_(std::move(root)), top_(std::move(top)) {}

  // Each file gets an allocation budget of its own size (the model's is for the model's file:
  // a texture decodes to many times its bytes).
  ReadResult readObject(const std::string& f, const osgDB::Options* o) override {
    return guarded(f, o, [&] { return ReadFileCallback::readObject(f, o); });
  }
  // A texture found but not decoded is an error: the plugin (osgdb_obj) would drop it, and the
  // model be published untextured.
  ReadResult readImage(const std::string& f, const osgDB::Options* o) override {
    if (!allowed(f, o)) return refused();
    AllocationBudget b(budget(f, o));
    ReadResult r = ReadFileCallback::readImage(f, o);
    if (!r.validImage()) {
      const std::string found = osgDB::findDataFile(f, o);
      std::lock_guard<std::mutex> lock(mutex_);
      if (error_.empty())
        error_ = "the texture " + (found.empty() ? f : found) +
                 " cannot be decoded (not an image OpenSceneGraph reads, or damaged)";
    }
    return r;
  }
  ReadResult readHeightField(const std::string& f, const osgDB::Options* o) override {
    return guarded(f, o, [&] { return ReadFileCallback::readHeightField(f, o); });
  }
  ReadResult readNode(const std::string& f, const osgDB::Options* o) override {
    return guarded(f, o, [&] { return ReadFileCallback::readNode(f, o); });
  }
  ReadResult readShader(const std::string& f, const osgDB::Options* o) override {
    return guarded(f, o, [&] { return ReadFileCallback::readShader(f, o); });
  }
  ReadResult readScript(const std::string& f, const osgDB::Options* o) override {
    return guarded(f, o, [&] { return ReadFileCallback::readScript(f, o); });
  }
  ReadResult openArchive(const std::string& f, osgDB::ReaderWriter::ArchiveStatus, unsigned int,
                         const osgDB::Options*) override {
    std::lock_guard<std::mutex> lock(mutex_);
    if (error_.empty()) error_ = f + ": archives are not read for models";
    return refused();
  }

  std::string error() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return error_;
  }
  // The real paths of the files read so far (the model itself not among them).
  std::vector<std::string> read() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return read_;
  }

 private:
  bool allowed(const std::string& file, const osgDB::Options* o) {
    const std::string found = osgDB::findDataFile(file, o);
    // (A file not found is refused, with no error: a plugin may try more than one name, as
    // osgdb_obj tries <its folder>/<map> and then <map>; a missing OBJ material or texture is
    // check_obj_file's error. Where it would resolve outside the root, that is the error.)
    const fs::path real =
        real_path(found.empty() ? fs::path(top_).parent_path() / fs::path(file) : fs::path(found));
    std::string why;
    std::error_code ec;
    if (!root_.empty() && !is_inside(real, root_)) {
      why = "the model refers to '" + file + "', which resolves to " + real.string() +
            ", outside " + root_.string() +
            " (copy it beside the manifest or pass --allow-outside-paths)";
    } else if (fs::exists(found, ec)) {
      const InputKind kind = InputKind::kModel;
      if (Status s = check_input_file(found, kind); !s.ok())
        why = "the model refers to " + s.message();
      else if (found != top_ && lowercase_extension(found) == ".obj") {
        ObjCheckOptions oo{root_};
        if (Status c = check_obj_file(found, oo); !c.ok()) why = c.message();
      } else if (found != top_ && lowercase_extension(found) == ".ply") {
        if (Status c = check_ply_file(found); !c.ok()) why = c.message();
      }
    }
    std::lock_guard<std::mutex> lock(mutex_);
    if (why.empty() && found.empty()) return false;
    if (why.empty()) {
      if (found != top_) read_.push_back(real.string());
      return true;
    }
    if (error_.empty()) error_ = why;
    return false;
  }
  static ReadResult refused() { return ReadResult(ReadResult::ERROR_IN_READING_FILE); }
  // A read of `f` if allowed, under an allocation budget of the file's own size.
  template <class Read>
  ReadResult guarded(const std::string& f, const osgDB::Options* o, Read read) {
    if (!allowed(f, o)) return refused();
    AllocationBudget b(budget(f, o));
    return read();
  }
  static size_t budget(const std::string& file, const osgDB::Options* o) {
    std::string found = osgDB::findDataFile(file, o);
    std::error_code ec;
    const uint64_t size = fs::file_size(found.empty() ? file : found, ec);
    return parse_budget(ec ? 0 : size);
  }

  fs::path root_;
  std::string top_;  // the model itself, checked by read_model
  mutable std::mutex mutex_;
  std::string error_;
  std::vector<std::string> read_;
};

// External node references (ProxyNode, PagedLOD) that osgDB left unloaded: the model is copied
// into tiles, so a reference would be written into the output and point wherever it points.
class ExternalRefs : public osg::NodeVisitor {
 public:
  ExternalRefs(fs::path root, fs::path dir)
      : NodeVisitor(TRAVERSE_ALL_CHILDREN), root_(std::move(root)), dir_(std::move(dir)) {}
  void apply(osg::ProxyNode& p) override {
    for (unsigned i = 0; i < p.getNumFileNames(); ++i)
      check(p.getFileName(i), p.getDatabasePath(), "ProxyNode");
    traverse(p);
  }
  void apply(osg::PagedLOD& p) override {
    for (unsigned i = 0; i < p.getNumFileNames(); ++i)
      check(p.getFileName(i), p.getDatabasePath(), "PagedLOD");
    traverse(p);
  }
  std::string error;

 private:
  void check(const std::string& file, const std::string& db, const char* what) {
    if (file.empty() || !error.empty()) return;
    fs::path p(file);
    if (p.is_relative()) p = (db.empty() ? dir_ : fs::path(db)) / p;
    const fs::path real = real_path(p);
    if (!root_.empty() && !is_inside(real, root_))
      error = std::string("the model's ") + what + " refers to '" + file + "', which resolves to " +
              real.string() + ", outside " + root_.string() +
              " (copy it beside the manifest or pass --allow-outside-paths)";
    else
      error = std::string("the model's ") + what + " refers to '" + file +
              "': external node references are not kept in tiles; merge that file into the model "
              "(osgconv)";
  }
  fs::path root_, dir_;
};

// Bounds of every vertex in the model's own coordinates (its transforms applied), in double so
// that nothing overflows on the way: the first vertex that is not finite or lies beyond
// kMaxModelCoordinate is the error. Node instances are counted, so a file that shares one
// subgraph under itself again and again (2^30 paths through 30 nodes) ends here.
class VertexBounds : public osg::NodeVisitor {
 public:
  VertexBounds() : NodeVisitor(TRAVERSE_ALL_CHILDREN) {}
  void apply(osg::Node& n) override {
    if (count()) traverse(n);
  }
  void apply(osg::Geometry& g) override {
    if (!count()) return;
    const auto* v = dynamic_cast<const osg::Vec3Array*>(g.getVertexArray());
    if (!v) return;
    const osg::Matrixd m = osg::computeLocalToWorld(getNodePath());
    for (const osg::Vec3& q : *v) {
      const osg::Vec3d w = osg::Vec3d(q) * m;
      for (double x : {w.x(), w.y(), w.z()})
        if (!std::isfinite(x) || std::fabs(x) > kMaxModelCoordinate) {
          error = "a vertex of geometry '" + g.getName() + "' lies at (" + shown(q.x()) + ", " +
                  shown(q.y()) + ", " + shown(q.z()) + ")" +
                  (m.isIdentity() ? std::string()
                                  : ", (" + shown(w.x()) + ", " + shown(w.y()) + ", " +
                                        shown(w.z()) + ") after the model's own transforms") +
                  ": coordinates must be finite and within +-1e8";
          return;
        }
      box.add(w.x(), w.y(), w.z());
    }
  }
  Bounds3 box;
  std::string error;

 private:
  static constexpr size_t kMaxNodes = 1000000;
  bool count() {
    if (error.empty() && ++nodes_ > kMaxNodes)
      error = "more than " + std::to_string(kMaxNodes) + " node instances";
    return error.empty();
  }
  static std::string shown(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", v);
    return b;
  }
  size_t nodes_ = 0;
};

// Reads an OSG-native file (.osgb .osgt .osg .ive) from memory, as tiles are read
// (tile_io.h parse_node): bounded allocations, no endless reads past a corrupt end.
Result<osg::ref_ptr<osg::Node>> parse_model(const std::string& path, osgDB::Options* opt) {
  auto bytes = read_input_file(path, InputKind::kModel);
  if (!bytes.ok()) return bytes.status();
  return parse_node(*bytes, path, opt);
}

// A plugin reading a file by name, under the allocation budget parse_node uses.
osg::ref_ptr<osg::Node> read_by_plugin(const std::string& path, osgDB::Options* opt) {
  std::error_code ec;
  const uint64_t size = fs::file_size(path, ec);
  AllocationBudget budget(parse_budget(ec ? 0 : size));
  return osgDB::readRefNodeFile(path, opt);
}

bool is_osg_native(const std::string& ext) {
  return ext == ".osgb" || ext == ".osgt" || ext == ".osg" || ext == ".ive";
}

}  // namespace

Result<osg::ref_ptr<osg::Node>> read_model(const std::string& given,
                                           const ModelReadOptions& options) {
  if (Status s = check_input_file(given, InputKind::kModel); !s.ok()) return s;
  // (Absolute: osgdb_obj names a texture as <its database path>/<map> first, and a relative
  // database path would be looked up again along the search path.)
  std::error_code ec;
  const fs::path abs = fs::absolute(given, ec);
  const std::string path = ec ? given : abs.lexically_normal().string();
  const std::string ext = lowercase_extension(path);
  const fs::path root = options.root.empty() ? fs::path() : real_path(options.root);
  std::vector<fs::path> referenced;
  if (ext == ".obj")
    if (Status s = check_obj_file(path, ObjCheckOptions{root, &referenced}); !s.ok()) return s;
  if (ext == ".ply")
    if (Status s = check_ply_file(path); !s.ok()) return s;
  osg::ref_ptr<osg::Node> n;
  if (is_gltf_path(path)) {
    std::vector<std::string> files;
    auto g = read_gltf(path, &files);  // tinygltf, not osgDB (runtime/gltf_io.h)
    if (!g.ok()) return g.status();
    for (const std::string& f : files) referenced.push_back(f);
    n = *g;
  } else {
    // OSG's OBJ reader turns models from y-up to z-up by itself; r3dm-edit reads them as written
    // and applies the manifest's up_axis instead, so one rule holds for every format.
    osg::ref_ptr<osgDB::Options> opt = new osgDB::Options(ext == ".obj" ? "noRotation" : "");
    osg::ref_ptr<ContainedReads> reads = new ContainedReads(root, path);
    opt->setReadFileCallback(reads.get());
    opt->setFindFileCallback(new BesideModel(fs::path(path).parent_path()));
    Status parsed;
    try {
      if (is_osg_native(ext)) {
        auto r = parse_model(path, opt.get());
        if (r.ok()) n = *r;
        parsed = r.status();
      } else {
        n = read_by_plugin(path, opt.get());
      }
    } catch (const std::bad_alloc&) {
      return Status::error(path + ": out of memory while reading the model");
    }
    if (const std::string e = reads->error(); !e.empty()) return Status::error(path + ": " + e);
    for (const std::string& f : reads->read()) referenced.push_back(f);
    if (!parsed.ok()) return parsed;
    if (!n)
      return Status::error(
          path + ": osgDB cannot read this model (is the plugin for its format installed?)");
  }
  // Before anything computes a bound or walks the triangles: every vertex finite and within
  // range after the model's own transforms, every index within its vertex array.
  VertexBounds vb;
  n->accept(vb);
  if (!vb.error.empty()) return Status::input_error(path + ": " + vb.error);
  if (Status s = check_model_geometries(*n); !s.ok())
    return Status::input_error(path + ": " + s.message());
  ExternalRefs refs(root, fs::path(path).parent_path());
  n->accept(refs);
  if (!refs.error.empty()) return Status::error(path + ": " + refs.error);
  if (options.files_read) {
    std::vector<std::string>& out = *options.files_read;
    out.clear();
    for (const fs::path& f : referenced) out.push_back(real_path(f).string());
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  }
  return n;
}

const std::vector<std::string>& model_formats() {
  static const std::vector<std::string> formats = {".osgb", ".osgt", ".osg",  ".ive",
                                                   ".obj",  ".3ds",  ".flt",  ".dae",
                                                   ".ply",  ".stl",  ".gltf", ".glb"};
  return formats;
}

std::vector<std::pair<std::string, std::string>> model_side_files(const std::string& path) {
  const std::vector<std::string>& formats = model_formats();
  if (std::find(formats.begin(), formats.end(), lowercase_extension(path)) == formats.end())
    return {};  // (a GeoJSON, a CSV: no model)
  std::vector<std::string> files;
  ModelReadOptions o;
  o.files_read = &files;
  if (!read_model(path, o).ok()) return {};
  const fs::path dir = real_path(fs::path(path)).parent_path();
  std::vector<std::pair<std::string, std::string>> out;
  for (const std::string& f : files) {
    std::string name = fs::path(f).lexically_relative(dir).string();
    out.push_back({name.empty() ? fs::path(f).filename().string() : name, f});
  }
  return out;
}

Result<Box3> model_bounds(const osg::Node& model) {
  VertexBounds vb;
  const_cast<osg::Node&>(model).accept(vb);
  if (!vb.error.empty()) return Status::input_error(vb.error);
  if (vb.box.empty()) return Status::error("model has no geometry");
  Box3 out;
  for (int k = 0; k < 3; ++k)
    out.min[size_t(k)] = vb.box.min[k], out.max[size_t(k)] = vb.box.max[k];
  return out;
}

}  // namespace r3dm
