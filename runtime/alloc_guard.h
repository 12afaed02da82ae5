#pragma once
// An allocation budget for the current thread while parsing a file r3dm-edit did not write.
//
// osgDB's readers size their arrays from counts stored in the file and allocate before they read
// (a 52 KB tile with a corrupt count asked for 8 GB). While an AllocationBudget lives, every
// operator new on this thread counts against it, and a request past it throws std::bad_alloc,
// which the reader reports as a corrupt file. This is why r3dm-edit replaces the global
// operator new and delete (alloc_guard.cc): thin wrappers of malloc and free that check the
// budget when one is set, and do nothing else. (Under ASan the sanitizer's allocator is used
// instead and the budget is not enforced; see alloc_guard.cc.)
#include <cstddef>
#include <cstdint>

namespace r3dm {

// What a parse of a file of `file_bytes` may allocate in all: generous for any real tile or
// model (decoded arrays are a few times the file), far below what a corrupt count asks for.
inline size_t parse_budget(uint64_t file_bytes) {
  return 64 * size_t(file_bytes) + (size_t(64) << 20);
}

class AllocationBudget {
 public:
  explicit AllocationBudget(size_t bytes);  // total bytes this thread may allocate in the scope
  ~AllocationBudget();
  AllocationBudget(const AllocationBudget&) = delete;
  AllocationBudget& operator=(const AllocationBudget&) = delete;
  bool exceeded() const;  // a request was refused (and bad_alloc thrown) in the scope

 private:
  size_t saved_left_;
  bool saved_active_;
};

}  // namespace r3dm
