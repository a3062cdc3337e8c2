#include "robot/realtime.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <ctime>

namespace robot::realtime {

Status setUp(bool lockMemory, int priority) {
  Status s;
  auto note = [&s](const std::string& n) { s.notes += (s.notes.empty() ? "" : "; ") + n; };
  if (lockMemory) {
    if (::mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
      s.memoryLocked = true;
    } else {
      note(std::string("memory not locked: ") + std::strerror(errno) + " (raise the memlock limit: ulimit -l)");
    }
  }
  if (priority > 0) {
    sched_param p{};
    p.sched_priority = priority;
    const int e = ::pthread_setschedparam(::pthread_self(), SCHED_FIFO, &p);
    if (e == 0) {
      s.priority = priority;
    } else {
      note("SCHED_FIFO " + std::to_string(priority) + " refused: " + std::strerror(e) +
           " (run with CAP_SYS_NICE or an rtprio limit); the normal scheduler is used");
    }
  }
  return s;
}

bool prefaultHeap(std::size_t bytes) {
  if (bytes == 0) return false;
  constexpr std::size_t kHuge = 2u << 20, kPage = 4096;
  auto* p = static_cast<char*>(std::malloc(bytes));
  if (!p) return false;
  const auto begin = (reinterpret_cast<std::uintptr_t>(p) + kHuge - 1) & ~(kHuge - 1);
  const auto end = (reinterpret_cast<std::uintptr_t>(p) + bytes) & ~(kHuge - 1);
  const bool huge = end > begin && ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE) == 0;
  for (std::size_t i = 0; i < bytes; i += kPage) static_cast<volatile char*>(p)[i] = 0;
  std::free(p);
  return huge;
}

double now() {
  timespec t;
  ::clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

void sleepUntil(double t) {
  timespec ts;
  ts.tv_sec = static_cast<time_t>(std::floor(t));
  ts.tv_nsec = static_cast<long>((t - std::floor(t)) * 1e9);
  if (ts.tv_nsec >= 1000000000L) ts.tv_sec += 1, ts.tv_nsec -= 1000000000L;
  while (::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

}  // namespace robot::realtime
