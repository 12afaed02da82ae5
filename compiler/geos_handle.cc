#include "compiler/geos_handle.h"

namespace r3dm {

GEOSContextHandle_t geos() {
  struct Handle {
    GEOSContextHandle_t h = GEOS_init_r();
    ~Handle() { GEOS_finish_r(h); }
  };
  thread_local Handle handle;
  return handle.h;
}

}  // namespace r3dm
