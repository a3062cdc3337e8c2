#pragma once
// Counts every heap allocation of the process (global operator new replaced in allocation_guard.cpp
// style: include this header in exactly one test file) and, with EIGEN_RUNTIME_NO_MALLOC, makes Eigen
// itself assert on any allocation inside the guarded scope.
#include <Eigen/Core>
#include <atomic>
#include <cstdlib>
#include <new>

namespace testing_support {
inline std::atomic<long> allocations{0};
inline std::atomic<bool> counting{false};

/// While alive: Eigen may not allocate, and every operator new is counted.
class NoMallocScope {
 public:
  NoMallocScope() {
    allocations = 0;
    counting = true;
    Eigen::internal::set_is_malloc_allowed(false);
  }
  ~NoMallocScope() {
    Eigen::internal::set_is_malloc_allowed(true);
    counting = false;
  }
  long count() const { return allocations.load(); }
};
}  // namespace testing_support

void* operator new(std::size_t size) {
  if (testing_support::counting) ++testing_support::allocations;
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
