#include "runtime/pager_check.h"

#include <chrono>
#include <map>
#include <mutex>
#include <osg/FrameStamp>
#include <osg/MatrixTransform>
#include <osg/NodeVisitor>
#include <osgDB/DatabasePager>
#include <osgDB/ReadFile>
#include <osgDB/Registry>
#include <thread>

#include "runtime/dataset.h"
#include "runtime/fsutil.h"
#include "runtime/root_file.h"
#include "runtime/tile_io.h"

namespace r3dm {

namespace fs = std::filesystem;

namespace {

// Sees every file osgDB is asked to read (in the pager's threads too). Files inside the dataset
// are read as r3dm-edit reads tiles (read_node: bounded, checked), so that a corrupt tile
// cannot hang or exhaust the check; anything else is recorded and not opened.
struct Recorder : osgDB::ReadFileCallback {
  fs::path root;
  std::mutex mu;
  std::map<std::string, bool> read;  // requested name -> loaded
  std::map<std::string, std::string> errors;
  using RR = osgDB::ReaderWriter::ReadResult;
  bool inside(const std::string& f) const {
    return fs::path(f).is_absolute() && path_within(f, root);
  }
  RR readNode(const std::string& f, const osgDB::Options*) override {
    if (!inside(f)) return note(f, RR(RR::FILE_NOT_FOUND));
    auto n = read_node(f);
    if (!n.ok()) {
      std::lock_guard<std::mutex> l(mu);
      errors[f] = n.status().message();
      return note_locked(f, RR(RR::ERROR_IN_READING_FILE));
    }
    return note(f, RR(n->get()));
  }
  RR readImage(const std::string& f, const osgDB::Options* o) override {
    return note(f, inside(f) ? ReadFileCallback::readImage(f, o) : RR(RR::FILE_NOT_FOUND));
  }
  RR readObject(const std::string& f, const osgDB::Options* o) override {
    return note(f, inside(f) ? ReadFileCallback::readObject(f, o) : RR(RR::FILE_NOT_FOUND));
  }
  RR note(const std::string& f, RR r) {
    std::lock_guard<std::mutex> l(mu);
    return note_locked(f, std::move(r));
  }
  RR note_locked(const std::string& f, RR r) {
    read[f] = read[f] || r.success();
    return r;
  }
};

// Forwards the PagedLODs' requests to the real pager, remembering what was asked this frame.
struct Requests : osg::NodeVisitor::DatabaseRequestHandler {
  osgDB::DatabasePager* pager = nullptr;
  std::set<std::string> asked;
  void requestNodeFile(const std::string& file, osg::NodePath& path, float priority,
                       const osg::FrameStamp* fs, osg::ref_ptr<osg::Referenced>& req,
                       const osg::Referenced* options) override {
    asked.insert(file);
    pager->requestNodeFile(file, path, priority, fs, req, options);
  }
};

struct Names : osg::NodeVisitor {
  Names() : osg::NodeVisitor(TRAVERSE_ALL_CHILDREN) {}
  void apply(osg::MatrixTransform& t) override {
    names.insert(t.getName());
    traverse(t);
  }
  std::set<std::string> names;
};

}  // namespace

Result<PagerReport> page_like_a_viewer(const fs::path& dataset) {
  std::error_code ec;
  const fs::path root = fs::canonical(dataset, ec);
  if (ec) return Status::input_error(dataset.string() + ": " + ec.message());
  auto ds = Dataset::open(root);
  if (!ds.ok()) return ds.status();
  osg::ref_ptr<Recorder> rec = new Recorder;
  rec->root = root;
  osgDB::Registry* reg = osgDB::Registry::instance();
  osg::ref_ptr<osgDB::ReadFileCallback> before = reg->getReadFileCallback();
  reg->setReadFileCallback(rec.get());
  PagerReport rep;
  // What a viewer opens: root.osgb (docs/dataset-format.md), else each root tile's file.
  osg::ref_ptr<osg::Group> scene = new osg::Group;
  std::error_code ec2;
  if (fs::exists(root / kRootFileName, ec2)) {
    osg::ref_ptr<osg::Node> n = osgDB::readRefNodeFile((root / kRootFileName).string());
    if (n)
      scene->addChild(n);
    else
      rep.problems.push_back((root / kRootFileName).string() + ": does not load");
  } else {
    for (const TileKey& k : ds->info.roots) {
      const fs::path f = root / ds->info.file_path(k);
      osg::ref_ptr<osg::Node> n = osgDB::readRefNodeFile(f.string());
      if (n)
        scene->addChild(n);
      else
        rep.problems.push_back(f.string() + ": the root file does not load");
    }
  }
  osg::ref_ptr<osgDB::DatabasePager> pager = osgDB::DatabasePager::create();
  pager->setDoPreCompile(false);                     // no graphics context here
  pager->setTargetMaximumNumberOfPageLOD(1u << 30);  // keep everything: we page the whole tree
  osg::ref_ptr<Requests> requests = new Requests;    // (Referenced: the visitor holds a ref_ptr)
  Requests& handler = *requests;
  handler.pager = pager.get();
  osg::ref_ptr<osg::FrameStamp> stamp = new osg::FrameStamp;
  const auto t0 = std::chrono::steady_clock::now();
  std::set<std::string> all_asked;
  for (unsigned frame = 1;; ++frame) {
    stamp->setFrameNumber(frame);
    stamp->setReferenceTime(double(frame));
    pager->signalBeginFrame(stamp.get());
    // A plain visitor's distance to the eye is 0: every PagedLOD wants its near children.
    osg::NodeVisitor nv(osg::NodeVisitor::TRAVERSE_ACTIVE_CHILDREN);
    nv.setDatabaseRequestHandler(&handler);
    nv.setFrameStamp(stamp.get());
    handler.asked.clear();
    scene->accept(nv);
    pager->signalEndFrame();
    pager->updateSceneGraph(*stamp);
    all_asked.insert(handler.asked.begin(), handler.asked.end());
    bool waiting = pager->getRequestsInProgress();
    {
      std::lock_guard<std::mutex> l(rec->mu);
      for (const std::string& f : handler.asked)
        if (!rec->read.count(f) || rec->read[f])
          waiting = true;  // not tried yet, or loaded and not merged
    }
    if (!waiting) break;
    if (std::chrono::steady_clock::now() - t0 > std::chrono::minutes(10)) {
      rep.problems.push_back("paging did not finish within 10 minutes");
      break;
    }
    if (!pager->getRequestsInProgress() && handler.asked.empty()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(handler.asked.empty() ? 0 : 1));
  }
  pager->cancel();
  reg->setReadFileCallback(before.get());
  for (const auto& [f, loaded] : rec->read) {
    const fs::path p(f);
    if (p.is_relative()) {
      rep.problems.push_back(f +
                             ": a link that resolves against the working folder (a DatabasePath "
                             "written into the file)");
      continue;
    }
    if (!path_within(p, root)) rep.opened_outside.push_back(fs::weakly_canonical(p, ec).string());
    if (!loaded)
      rep.problems.push_back(rec->errors.count(f) ? rec->errors[f]
                                                  : f + ": a PagedLOD child that does not load");
    else
      ++rep.files_paged;
  }
  Names names;
  scene->accept(names);
  rep.transforms = std::move(names.names);
  return rep;
}

}  // namespace r3dm
