#include "tests/sculpt_tool.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <osg/Geode>
#include <osg/Geometry>
#include <osgDB/ReadFile>
#include <osgDB/WriteFile>

#include "runtime/dataset.h"
#include "tests/test_util.h"

namespace r3dm::test {

namespace fs = std::filesystem;

void sculpt(const fs::path& in, const fs::path& out, double cx, double cy, double radius,
            double depth, double border_x) {
  osg::ref_ptr<osgDB::Options> opt =
      new osgDB::Options(in.extension() == ".obj" ? "noRotation" : "");
  osg::ref_ptr<osg::Node> n = osgDB::readRefNodeFile(in.string(), opt.get());
  ASSERT_TRUE(n);
  struct V : osg::NodeVisitor {
    V() : osg::NodeVisitor(TRAVERSE_ALL_CHILDREN) {}
    void apply(osg::Geode& g) override {
      for (unsigned i = 0; i < g.getNumDrawables(); ++i)
        if (auto* geom = g.getDrawable(i)->asGeometry())
          if (auto* v = dynamic_cast<osg::Vec3Array*>(geom->getVertexArray())) {
            for (osg::Vec3& p : *v) {
              const double r = std::hypot(p.x() - cx, p.y() - cy);
              if (r < radius) p.z() -= float(depth * (1 - (r / radius) * (r / radius)));
              if (std::isfinite(bx) && std::fabs(p.x() - bx) < 1e-3) p.z() += 1.0f;
            }
            v->dirty();
          }
    }
    double cx, cy, radius, depth, bx;
  } v;
  v.cx = cx, v.cy = cy, v.radius = radius, v.depth = depth, v.bx = border_x;
  n->accept(v);
  ASSERT_TRUE(osgDB::writeNodeFile(
      *n, out.string(),
      new osgDB::Options(out.extension() == ".osgt" ? "WriteImageHint=IncludeData" : "")));
}

std::vector<LevelMiss> coarse_misses(const fs::path& src, const fs::path& out,
                                     const std::array<double, 4>& region) {
  std::vector<LevelMiss> misses;
  auto ds = Dataset::open(src);
  if (!ds.ok()) return ADD_FAILURE() << ds.status().message(), misses;
  const DatasetInfo& info = ds->info;
  const int leaf = info.grid.leaf_level;
  const LevelSurface fine_src = level_surface(src, leaf), fine_out = level_surface(out, leaf);
  for (int L = info.root_level; L < leaf; ++L) {
    const LevelSurface was = level_surface(src, L), now = level_surface(out, L);
    const double s = info.sample_spacing(L);
    LevelMiss m;
    m.level = L, m.bound = info.tin_error * s;
    // (Every quarter sample: the level's own grid points, the cells' centres and between.)
    const double q = s / 4;
    for (double x = std::floor(region[0] / q) * q; x < region[2]; x += q)
      for (double y = std::floor(region[1] / q) * q; y < region[3]; y += q) {
        if (x <= region[0] || y <= region[1]) continue;
        const auto a = was.at(x, y), b = now.at(x, y), fa = fine_src.at(x, y),
                   fb = fine_out.at(x, y);
        if (!a || !b || !fa || !fb) continue;
        const double miss = std::fabs(*b - (*a + (*fb - *fa)));
        ++m.points;
        m.over += miss > m.bound + 1e-3;
        if (miss > m.worst) {
          char at[64];
          std::snprintf(at, sizeof at, "(%.2f, %.2f)", x, y);
          m.worst = miss, m.worst_at = at;
        }
      }
    misses.push_back(m);
  }
  return misses;
}

}  // namespace r3dm::test
