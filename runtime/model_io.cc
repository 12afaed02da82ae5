#include "runtime/model_io.h"

#include <mutex>
#include <new>
#include <osg/ComputeBoundsVisitor>
#include <osg/PagedLOD>
#include <osg/ProxyNode>
#include <osgDB/FileUtils>
#include <osgDB/ReadFile>

#include "runtime/fsutil.h"
#include "runtime/gltf_io.h"
#include "runtime/input_file.h"
#include "runtime/obj_check.h"
#include "runtime/ply_check.h"

namespace r3dm {

namespace fs = std::filesystem;

namespace {

// Checks each file osgDB is asked to open on behalf of one model; the first refusal is kept so
// read_model can report it instead of the plugin's vaguer failure.
class ContainedReads : public osgDB::ReadFileCallback {
 public:
  using ReadResult = osgDB::ReaderWriter::ReadResult;
  ContainedReads(fs::path root, std::string top) : root_(std::move(root)), top_(std::move(top)) {}

  ReadResult readObject(const std::string& f, const osgDB::Options* o) override {
    return allowed(f, o) ? ReadFileCallback::readObject(f, o) : refused();
  }
  ReadResult readImage(const std::string& f, const osgDB::Options* o) override {
    return allowed(f, o) ? ReadFileCallback::readImage(f, o) : refused();
  }
  ReadResult readHeightField(const std::string& f, const osgDB::Options* o) override {
    return allowed(f, o) ? ReadFileCallback::readHeightField(f, o) : refused();
  }
  ReadResult readNode(const std::string& f, const osgDB::Options* o) override {
    return allowed(f, o) ? ReadFileCallback::readNode(f, o) : refused();
  }
  ReadResult readShader(const std::string& f, const osgDB::Options* o) override {
    return allowed(f, o) ? ReadFileCallback::readShader(f, o) : refused();
  }
  ReadResult readScript(const std::string& f, const osgDB::Options* o) override {
    return allowed(f, o) ? ReadFileCallback::readScript(f, o) : refused();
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

 private:
  bool allowed(const std::string& file, const osgDB::Options* o) {
    std::string found = osgDB::findDataFile(file, o);
    if (found.empty()) found = file;
    std::string why;
    const fs::path real = real_path(found);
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
    if (why.empty()) return true;
    std::lock_guard<std::mutex> lock(mutex_);
    if (error_.empty()) error_ = why;
    return false;
  }
  static ReadResult refused() { return ReadResult(ReadResult::ERROR_IN_READING_FILE); }

  fs::path root_;
  std::string top_;  // the model itself, checked by read_model
  mutable std::mutex mutex_;
  std::string error_;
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

}  // namespace

Result<osg::ref_ptr<osg::Node>> read_model(const std::string& path,
                                           const ModelReadOptions& options) {
  if (Status s = check_input_file(path, InputKind::kModel); !s.ok()) return s;
  const std::string ext = lowercase_extension(path);
  const fs::path root = options.root.empty() ? fs::path() : real_path(options.root);
  if (ext == ".obj")
    if (Status s = check_obj_file(path, ObjCheckOptions{root}); !s.ok()) return s;
  if (ext == ".ply")
    if (Status s = check_ply_file(path); !s.ok()) return s;
  if (is_gltf_path(path)) return read_gltf(path);  // tinygltf, not osgDB (runtime/gltf_io.h)
  // OSG's OBJ reader turns models from y-up to z-up by itself; r3dm-edit reads them as written
  // and applies the manifest's up_axis instead, so one rule holds for every format.
  osg::ref_ptr<osgDB::Options> opt = new osgDB::Options(ext == ".obj" ? "noRotation" : "");
  osg::ref_ptr<ContainedReads> reads = new ContainedReads(root, path);
  opt->setReadFileCallback(reads.get());
  osg::ref_ptr<osg::Node> n;
  try {
    n = osgDB::readRefNodeFile(path, opt.get());
  } catch (const std::bad_alloc&) {
    return Status::error(path + ": out of memory while reading the model");
  }
  if (const std::string e = reads->error(); !e.empty()) return Status::error(path + ": " + e);
  if (!n)
    return Status::error(
        path + ": osgDB cannot read this model (is the plugin for its format installed?)");
  ExternalRefs refs(root, fs::path(path).parent_path());
  n->accept(refs);
  if (!refs.error.empty()) return Status::error(path + ": " + refs.error);
  return n;
}

Result<Box3> model_bounds(const osg::Node& model) {
  osg::ComputeBoundsVisitor cb;
  const_cast<osg::Node&>(model).accept(cb);
  const osg::BoundingBox& b = cb.getBoundingBox();
  if (!b.valid()) return Status::error("model has no geometry");
  Box3 out;
  out.min = {b.xMin(), b.yMin(), b.zMin()};
  out.max = {b.xMax(), b.yMax(), b.zMax()};
  return out;
}

}  // namespace r3dm
