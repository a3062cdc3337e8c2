// Ipopt's task timers, with our definitions. Ipopt 3.11 times every task of every iteration
// (TimedTask::Start and End) with Ipopt::CpuTime() and Ipopt::SysTime(), each a getrusage system call on
// the whole process: about 290 calls per footstep MPC update, 14 % of a seeded one, and 3.11 has no
// option to stop them (3.14's timing_statistics). Both are exported functions that libipopt calls
// through its PLT, so these definitions, linked into every binary that links ocp (ocp/CMakeLists.txt),
// replace Ipopt's: the calling thread's user and system CPU time (RUSAGE_THREAD: a solve's own time,
// even while other threads run), one getrusage for a pair of readings taken together (Start and End
// each read both, back to back).
#include <sys/resource.h>

#include <ctime>

#include "ocp/ipopt_mpc.hpp"

namespace {

struct Sample {
  double user = 0.0, sys = 0.0, at = 0.0;  // CPU times (s); when taken (s, monotonic clock)
  bool userUnread = false, sysUnread = false;
  long count = 0;
};
thread_local Sample sample;

constexpr double kPair = 1e-5;  // s: a second reading within this of the first is served by its sample

double monotonic() {
  timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);  // (vDSO: no system call)
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double seconds(const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); }

void take() {
  rusage r;
  getrusage(RUSAGE_THREAD, &r);
  sample.user = seconds(r.ru_utime), sample.sys = seconds(r.ru_stime), sample.at = monotonic();
  ++sample.count;
}

}  // namespace

namespace Ipopt {

double CpuTime() {
  if (sample.userUnread && monotonic() - sample.at < kPair) return sample.userUnread = false, sample.user;
  take();
  sample.sysUnread = true, sample.userUnread = false;
  return sample.user;
}

double SysTime() {
  if (sample.sysUnread && monotonic() - sample.at < kPair) return sample.sysUnread = false, sample.sys;
  take();
  sample.userUnread = true, sample.sysUnread = false;
  return sample.sys;
}

}  // namespace Ipopt

long ocp::ipoptTimerSamplesOnThisThread() { return sample.count; }
