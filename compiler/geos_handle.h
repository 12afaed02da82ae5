#pragma once
// GEOS's thread-safe C API with one context per thread, and an owning pointer for its geometries.
#include <geos_c.h>

#include <memory>

namespace r3dm {

// The calling thread's GEOS context (contexts are not shared between threads).
GEOSContextHandle_t geos();

struct GeomDeleter {
  void operator()(GEOSGeometry* g) const { GEOSGeom_destroy_r(geos(), g); }
};
using Geom = std::unique_ptr<GEOSGeometry, GeomDeleter>;

}  // namespace r3dm
