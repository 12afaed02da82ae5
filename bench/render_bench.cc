// osgviewer-style frame statistics of an original and an edited dataset at fixed cameras
// (the seed's Table 4.1 draw times). Needs a display: bench/render.sh runs it under Xvfb + Mesa
// (software rendering, so the absolute numbers say little; the ratios are the point).
//
//   bench/render.sh ORIGINAL_DATASET EDITED_DATASET [FRAMES]  (osg::Stats keeps the last 25 frames)
#include <cstdio>
#include <filesystem>
#include <osg/Notify>
#include <osgDB/ReadFile>
#include <osgViewer/Viewer>

#include "runtime/dataset.h"

using namespace r3dm;
namespace fs = std::filesystem;

struct Times {
  double cull = 0, draw = 0, frame = 0;
  int frames = 0;
};

Times run(const fs::path& ds, const osg::Vec3d& eye, const osg::Vec3d& center, int frames) {
  auto d = Dataset::open(ds);
  osg::ref_ptr<osg::Group> root = new osg::Group;
  for (const TileKey& k : d->info.roots)
    root->addChild(osgDB::readRefNodeFile(d->file(k).string()));
  osgViewer::Viewer viewer;
  viewer.setUpViewInWindow(0, 0, 800, 600);
  viewer.setSceneData(root.get());
  viewer.getCamera()->setViewMatrixAsLookAt(eye, center, osg::Vec3d(0, 0, 1));
  viewer.getDatabasePager()->setDoPreCompile(true);
  viewer.realize();
  viewer.getViewerStats()->collectStats("frame_rate", true);
  viewer.getCamera()->getStats()->collectStats("rendering", true);
  viewer.getCamera()->getStats()->collectStats("gpu", true);
  // Let the pager load what this view needs, then measure.
  for (int i = 0; i < 400 && (i < 120 || viewer.getDatabasePager()->getRequestsInProgress()); ++i)
    viewer.frame();
  Times t;
  const unsigned first = viewer.getViewerStats()->getLatestFrameNumber() + 1;
  for (int i = 0; i < frames; ++i) viewer.frame();
  osg::Stats* s = viewer.getCamera()->getStats();
  for (unsigned f = first; f < first + unsigned(frames); ++f) {
    double c = 0, dr = 0;
    if (s->getAttribute(f, "Cull traversal time taken", c) &&
        s->getAttribute(f, "Draw traversal time taken", dr)) {
      t.cull += c * 1e3, t.draw += dr * 1e3, ++t.frames;
    }
  }
  if (t.frames) t.cull /= t.frames, t.draw /= t.frames;
  return t;
}

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s ORIGINAL EDITED [FRAMES]\n", argv[0]);
    return 2;
  }
  osg::setNotifyLevel(osg::WARN);
  const int frames = argc > 3 ? std::atoi(argv[3]) : 100;
  auto d = Dataset::open(argv[1]);
  if (!d.ok()) {
    std::fprintf(stderr, "%s: %s\n", argv[1], d.status().message().c_str());
    return 1;
  }
  const auto& e = d->info.extent;
  const osg::Vec3d c(0.5 * (e.min[0] + e.max[0]), 0.5 * (e.min[1] + e.max[1]), e.min[2]);
  const double span = e.max[0] - e.min[0];
  const struct {
    const char* name;
    osg::Vec3d eye;
  } views[] = {{"overview", c + osg::Vec3d(0, -span, span)},
               {"low oblique", c + osg::Vec3d(-0.3 * span, -0.3 * span, 0.12 * span)}};
  std::printf("view         | cull ms orig -> edited | draw ms orig -> edited | frames\n");
  // The first viewer a process opens draws its first view several times faster than any later
  // one under Xvfb + llvmpipe (whichever dataset it shows): a warm-up run goes first, so both
  // measured runs are later ones.
  run(argv[1], views[0].eye, c, frames);
  for (const auto& v : views) {
    const Times a = run(argv[1], v.eye, c, frames), b = run(argv[2], v.eye, c, frames);
    std::printf("%-12s | %6.3f -> %6.3f (%+5.1f%%) | %6.3f -> %6.3f (%+5.1f%%) | %d\n", v.name,
                a.cull, b.cull, 100 * (b.cull - a.cull) / std::max(1e-9, a.cull), a.draw, b.draw,
                100 * (b.draw - a.draw) / std::max(1e-9, a.draw), a.frames);
  }
  return 0;
}
