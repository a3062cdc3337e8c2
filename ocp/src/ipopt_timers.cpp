// Ipopt's task timers, with our definitions. Ipopt 3.11 times every task of every iteration
// (TimedTask::Start and End) with Ipopt::CpuTime() and Ipopt::SysTime(), each a getrusage system call:
// about 290 per footstep MPC update, and 3.11 has no option to stop them (3.14's timing_statistics). In a
// virtual machine a system call is costly: with one getrusage per pair of readings a warm footstep
// update still ran 1.17–1.26× slower (measured, README). Both are exported functions that
// libipopt calls through its PLT, so these definitions, linked into every binary that links ocp
// (ocp/CMakeLists.txt), replace Ipopt's, and make no system call: CpuTime() reads the monotonic clock
// (steady_clock: CLOCK_MONOTONIC, through the vDSO), SysTime() is 0. Ipopt's "CPU" times
// (print_timing_statistics, its summary) are therefore elapsed times: a solve's CPU time while its
// thread runs unpreempted, more when it is not; its max_cpu_time limits elapsed time.
#include <chrono>

#include "ocp/ipopt_mpc.hpp"

namespace {
thread_local long readings = 0;
}  // namespace

namespace Ipopt {

double CpuTime() {
  ++readings;
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double SysTime() {
  ++readings;
  return 0.0;
}

}  // namespace Ipopt

long ocp::ipoptTimerReadingsOnThisThread() { return readings; }
