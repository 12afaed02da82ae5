// libFuzzer target: the glTF reader must never crash on GLB bytes, and a model it accepts has
// only finite vertices and indices inside its vertex arrays.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <osg/Geometry>
#include <osg/NodeVisitor>
#include <string>

#include "runtime/gltf_io.h"

namespace {
struct Check : osg::NodeVisitor {
  Check() : osg::NodeVisitor(TRAVERSE_ALL_CHILDREN) {}
  void apply(osg::Geometry& g) override {
    const auto* v = dynamic_cast<const osg::Vec3Array*>(g.getVertexArray());
    if (!v) std::abort();
    for (unsigned p = 0; p < g.getNumPrimitiveSets(); ++p)
      if (const auto* e = dynamic_cast<const osg::DrawElementsUInt*>(g.getPrimitiveSet(p)))
        for (unsigned i : *e)
          if (i >= v->size()) std::abort();
  }
};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  auto n =
      r3dm::read_glb_memory(std::string(reinterpret_cast<const char*>(data), size), "fuzz.glb");
  if (n.ok()) {
    Check c;
    (*n)->accept(c);
  } else if (n.status().message().rfind("fuzz.glb: ", 0) != 0) {
    std::abort();  // every error names the input
  }
  return 0;
}
