#include "runtime/alloc_guard.h"

#include <cstdlib>
#include <new>

namespace r3dm {
namespace {
thread_local bool t_active = false;
thread_local size_t t_left = 0;
thread_local bool t_exceeded = false;
}  // namespace

AllocationBudget::AllocationBudget(size_t bytes) : saved_left_(t_left), saved_active_(t_active) {
  t_active = true;
  t_left = bytes;
  t_exceeded = false;
}

AllocationBudget::~AllocationBudget() {
  t_active = saved_active_;
  t_left = saved_left_;
}

bool AllocationBudget::exceeded() const { return t_exceeded; }

namespace {
[[maybe_unused]] void* allocate(size_t n) {
  if (t_active) {
    if (n > t_left) {
      t_exceeded = true;
      throw std::bad_alloc();
    }
    t_left -= n;
  }
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
}  // namespace

}  // namespace r3dm

// The replaceable global allocation functions (see alloc_guard.h for why). Not under a
// sanitizer: its runtime owns operator new and delete there (shared libraries bind to it, and a
// replacement here would pair its new with our free), and it enforces its own allocation limit
// (./dev runs the sanitized tests with allocator_may_return_null=1, so a huge request throws
// std::bad_alloc as it does here).
#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define R3DM_SANITIZED 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define R3DM_SANITIZED 1
#endif
#ifndef R3DM_SANITIZED
void* operator new(size_t n) { return r3dm::allocate(n); }
void* operator new[](size_t n) { return r3dm::allocate(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, size_t) noexcept { std::free(p); }
void operator delete[](void* p, size_t) noexcept { std::free(p); }
#endif  // R3DM_SANITIZED
