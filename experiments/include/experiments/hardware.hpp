#pragma once
// solo12_run: the walking controller on the wall clock at 1 kHz against a robot over the network (a
// Solo-12 board or solo12_board_emulator), written to a run folder like solo12_walk's.
#include <array>
#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "ocp/reference.hpp"
#include "robot/realtime.hpp"
#include "robot/udp_robot.hpp"
#include "experiments/walk.hpp"
#include "wbc/controller.hpp"

namespace experiments {

/// The real-time loop's setup.
struct RealTimeConfig {
  int priority = 80;        ///< SCHED_FIFO priority of the control thread when permitted (0: normal scheduler)
  bool lockMemory = true;   ///< mlockall
  double watchdog = 0.015;  ///< s: the control thread silent this long → the watchdog thread disables the board

  template <class V>
  void fields(V& v) {
    v("priority", priority);
    v("lock_memory", lockMemory);
    v("watchdog", watchdog);
  }
  void validate() const {
    robot::config::require(priority >= 0 && priority <= 99, "priority", priority, "in [0, 99]");
    robot::config::require(watchdog >= 0.002 && watchdog <= 1.0, "watchdog", watchdog, "in [0.002, 1] s");
  }
};

/// A hardware run. Strict YAML; defaults in experiments/configs/run.yaml. The controller must run its
/// MPC in its own thread on the wall clock (controller.mpc_mode: thread, controller.timing: wall).
struct RunConfig {
  std::string scenario = "forward";  ///< forward | s-curve | stand | turn | custom (then `knots`)
  std::vector<ocp::VelocityProfile::Knot> knots;
  double timeScale = 1.0;
  double duration = 0.0;  ///< s of walking; 0: the scenario's own (last knot + 1 s)
  wbc::ControllerConfig controller = realTimeController();
  robot::LinkConfig link;
  RealTimeConfig realtime;

  static wbc::ControllerConfig realTimeController() {
    wbc::ControllerConfig c;
    c.mpcMode = wbc::MpcMode::Thread;
    c.timing = ocp::SolveClock::Wall;
    return c;
  }
  template <class V>
  void fields(V& v) {
    v("scenario", scenario);
    v("knots", knots);
    v("time_scale", timeScale);
    v("duration", duration);
    v("controller", controller);
    v("link", link);
    v("realtime", realtime);
  }
  void validate() const;
  ocp::VelocityProfile profile() const;
};

/// Quantiles of one tick-timing quantity (s).
struct TimingStats {
  double p50 = 0.0, p99 = 0.0, max = 0.0;
};

/// What a hardware run measured (controller side: the estimate, not a ground truth; wall clock).
struct RunSummary {
  std::string mpc;
  bool completed = false;          ///< the scenario ran to its end without damping or error
  std::string error, dampingReason;
  double walkedSeconds = 0.0;
  long ticks = 0;
  long overruns = 0;               ///< ticks whose work ended after the next tick was due
  long resyncs = 0;                ///< times the loop fell over 50 ms behind and restarted its schedule
  TimingStats period, wakeLatency, compute;  ///< between wake-ups; wake-up after the due time; read-compute-send
  std::vector<long> periodHistogram;          ///< ticks per 10 µs bin of the period, from 0 (last bin: longer)
  robot::realtime::Status realtime;
  robot::LinkStats link;
  long watchdogFired = 0;          ///< episodes of the control thread silent over realtime.watchdog
  long droppedRows = 0;            ///< time-series rows the logging thread could not keep up with
  double solveMedian = 0.0, solveP99 = 0.0;  ///< primary MPC solve wall time (s)
  /// v_x, v_y, ω_z tracking as in a simulated walk (TrackingMetrics: the same definition), from the estimate
  std::array<ComponentTracking, 3> tracking;
  double rmsForward = 0.0;         ///< tracking[0].rmsHold: the estimated v_x's RMS error in its hold phase (m/s)
  wbc::ControllerStats stats;
};

inline constexpr double kHistogramBin = 10e-6;   ///< s
inline constexpr int kHistogramBins = 300;       ///< 0–3 ms

/// Connects to the board (config.link), then runs the controller at its control period on the
/// monotonic clock with absolute sleeps: each tick reads the newest sensor packet, computes (the MPC in
/// the controller's own thread, its plan taken up without blocking) and sends the command. Writes
/// `outDir`: config.yaml, metadata.json, timeseries.csv (by a logging thread, flushed every second),
/// mpc.csv, summary.json, tick_timing.csv (each tick's wall-clock timing), tick_histogram.csv (the period
/// histogram) and tick_jitter.svg. A link silent over
/// link.link_timeout, the controller's damping mode, a stop request or an error ends the run: the
/// board is disabled (it damps), the files are completed, and the error is rethrown (damping is
/// reported, not thrown).
RunSummary runOnRobot(const RunConfig& config, const std::string& outDir, const std::string& command = "",
                      const std::function<void(const std::string&)>& progress = {},
                      const std::atomic<bool>* stop = nullptr);

}  // namespace experiments
