// robot::realtime: the heap faulted in ahead of the work that needs it.
#include "robot/realtime.hpp"

#include <dlfcn.h>
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <cstring>
#include <memory>

namespace {

long minorFaults() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_minflt;
}

// With the executables' allocator (tcmalloc keeps freed memory), 32 MB allocated and written after a
// 64 MB prefault cost a small fraction of the 8192 page faults of their first touch.
TEST(Realtime, APrefaultedHeapServesLaterAllocationsWithoutPageFaults) {
  if (!dlsym(RTLD_DEFAULT, "tc_version")) GTEST_SKIP() << "not linked with tcmalloc (a sanitizer build)";
  robot::realtime::prefaultHeap(std::size_t{64} << 20);
  const long before = minorFaults();
  constexpr std::size_t kBytes = std::size_t{32} << 20;
  std::unique_ptr<char[]> block(new char[kBytes]);
  std::memset(block.get(), 1, kBytes);
  const long faults = minorFaults() - before;
  EXPECT_LT(faults, 8192 / 4) << "32 MB took " << faults << " page faults after the prefault";
}

TEST(Realtime, NothingToPrefault) { EXPECT_FALSE(robot::realtime::prefaultHeap(0)); }

}  // namespace
