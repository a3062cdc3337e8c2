#pragma once
// What a 1 kHz loop on a general-purpose Linux needs: memory locked, a real-time priority when the
// process is permitted one (and said when it is not), absolute-time sleeps on the monotonic clock; and
// a heap faulted in before the work that needs it.
#include <cstddef>
#include <string>

namespace robot::realtime {

/// What could be set up; `notes` says what could not and why (e.g. "SCHED_FIFO 80 refused: Operation
/// not permitted (run with CAP_SYS_NICE or an rtprio limit)").
struct Status {
  bool memoryLocked = false;
  int priority = 0;  ///< SCHED_FIFO priority of the calling thread (0: the normal scheduler)
  std::string notes;
};

/// Locks current and future memory (if lockMemory) and gives the calling thread SCHED_FIFO `priority`
/// (if > 0). Never throws: what fails is reported.
Status setUp(bool lockMemory, int priority);

/// Touches `bytes` of the allocator's heap once, so that later allocations reuse memory already
/// mapped instead of page-faulting it in 4 kB at a time: malloc, transparent huge pages asked for
/// (madvise, where the kernel offers them), every page written, free. An allocator that keeps freed
/// memory (tcmalloc, the executables' allocator) hands these pages out again; one that unmaps large
/// blocks (glibc's) loses only the time spent. Returns whether the kernel took the request for huge
/// pages (it may still map small ones).
bool prefaultHeap(std::size_t bytes);

/// Seconds on CLOCK_MONOTONIC.
double now();
/// Sleeps until CLOCK_MONOTONIC reaches t (s), absolute (no drift from the wake-up latency).
void sleepUntil(double t);

}  // namespace robot::realtime
