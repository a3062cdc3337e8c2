#include "experiments/hardware.hpp"

#include <array>
#include <cmath>
#include <filesystem>
#include <random>
#include <stdexcept>
#include <thread>

#include "experiments/plot.hpp"
#include "experiments/walk.hpp"
#include "robot/solo12.hpp"
#include "experiments/run_loop.hpp"
#include "observers.hpp"
#include "run_folder.hpp"

namespace experiments {

using robot::Vector3;

void RunConfig::validate() const {
  using robot::config::require;
  validateScenario(scenario, knots, timeScale);
  require(duration >= 0.0 && duration <= 3600.0, "duration", duration, "in [0, 3600] s");
  require(controller.mpcMode == wbc::MpcMode::Thread, "controller.mpc_mode", robot::config::name(controller.mpcMode),
          "'thread' on the wall clock (a solve never runs inside the 1 kHz tick)");
  require(controller.timing == ocp::SolveClock::Wall, "controller.timing", robot::config::name(controller.timing),
          "'wall' (a real-time run)");
  controller.validate();
  link.validate();
  realtime.validate();
}

ocp::VelocityProfile RunConfig::profile() const { return scenarioProfile(scenario, knots, timeScale); }

namespace {

/// Over this far behind its schedule (s), the loop restarts the schedule from now.
constexpr double kResyncLag = 0.05;
/// Disable commands sent when a run ends (the board damps from the first it receives).
constexpr int kDisablePackets = 5;

/// Disables the board from its own thread when the control thread has not finished a tick for
/// `timeout` s (stuck in a call, starved): a disabled command every millisecond while that lasts.
class Watchdog {
 public:
  Watchdog(robot::UdpRobot& link, double timeout) : link_(link), timeout_(timeout) {
    beat();
    thread_ = std::thread([this] { run(); });
  }
  ~Watchdog() {
    done_ = true;
    thread_.join();
  }
  void beat() { last_.store(robot::realtime::now(), std::memory_order_release); }
  long fired() const { return fired_.load(); }

 private:
  void run() {
    bool firing = false;
    while (!done_.load()) {
      const bool silent = robot::realtime::now() - last_.load(std::memory_order_acquire) > timeout_;
      if (silent) link_.sendDisable();
      if (silent && !firing) ++fired_;
      firing = silent;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
  robot::UdpRobot& link_;
  double timeout_;
  std::atomic<double> last_{0.0};
  std::atomic<bool> done_{false};
  std::atomic<long> fired_{0};
  std::thread thread_;
};

TimingStats stats(const std::vector<double>& x) {
  TimingStats s;
  if (x.empty()) return s;
  s.p50 = detail::percentile(x, 0.5), s.p99 = detail::percentile(x, 0.99);
  s.max = *std::max_element(x.begin(), x.end());
  return s;
}

void writeSummary(const RunSummary& s, const std::string& path, const std::string& command) {
  detail::File f(path);
  const auto timing = [](const TimingStats& t) {
    char b[128];
    std::snprintf(b, sizeof b, "{\"p50\": %.7f, \"p99\": %.7f, \"max\": %.7f}", t.p50, t.p99, t.max);
    return std::string(b);
  };
  const robot::LinkStats& l = s.link;
  std::fprintf(f.get(),
               "{\n  \"mpc\": %s,\n  \"command\": %s,\n  \"completed\": %s,\n  \"error\": %s,\n  \"damping_reason\": %s,\n"
               "  \"walked_s\": %.3f,\n  \"ticks\": %ld,\n  \"overruns\": %ld,\n  \"resyncs\": %ld,\n"
               "  \"period_s\": %s,\n  \"wake_latency_s\": %s,\n  \"compute_s\": %s,\n"
               "  \"realtime\": {\"memory_locked\": %s, \"priority\": %d, \"notes\": %s},\n"
               "  \"link\": {\"sensor_packets\": %ld, \"reads_without_new\": %ld, \"commands_sent\": %ld, \"send_failures\": %ld,\n"
               "           \"refused\": %s, \"refused_total\": %ld, \"longest_gap_s\": %.4f,\n"
               "           \"board_packet_loss\": %u, \"board_last_command\": %u, \"board_timed_out\": %s},\n"
               "  \"watchdog_fired\": %ld,\n  \"dropped_rows\": %ld,\n  \"velocity_source\": \"estimate\",\n"
               "  \"tracking\": %s,\n  \"rms_forward_mps\": %.5f,\n"
               "  \"solve_s\": {\"median\": %.6f, \"p99\": %.6f},\n  \"mpc_updates\": %d,\n"
               "  \"fallbacks\": %s,\n  \"qp_failures\": %d\n}\n",
               detail::quote(s.mpc).c_str(), detail::quote(command).c_str(), s.completed ? "true" : "false",
               s.error.empty() ? "null" : detail::quote(s.error).c_str(), detail::quote(s.dampingReason).c_str(),
               s.walkedSeconds, s.ticks, s.overruns, s.resyncs, timing(s.period).c_str(), timing(s.wakeLatency).c_str(),
               timing(s.compute).c_str(), s.realtime.memoryLocked ? "true" : "false", s.realtime.priority,
               detail::quote(s.realtime.notes).c_str(), l.sensorPackets, l.readsWithoutNew, l.commandsSent, l.sendFailures,
               l.refused.json().c_str(), l.refused.total(), l.longestGap, static_cast<unsigned>(l.boardPacketLoss),
               static_cast<unsigned>(l.boardLastCommand), l.boardTimedOut ? "true" : "false", s.watchdogFired, s.droppedRows,
               detail::trackingJson(s.tracking).c_str(), s.rmsForward, s.solveMedian, s.solveP99, s.stats.mpcUpdates,
               detail::fallbacksJson(s.stats).c_str(), s.stats.qpFailures);
}

void writeTiming(const RunSummary& s, const std::vector<double>& t, const std::vector<double>& period,
                 const std::vector<double>& compute, const std::string& outDir, const std::string& title) {
  {
    detail::File f(outDir + "/tick_histogram.csv");
    std::fprintf(f.get(), "period_bin_start_s,ticks\n");
    for (int b = 0; b < kHistogramBins; ++b) std::fprintf(f.get(), "%.6f,%ld\n", b * kHistogramBin, s.periodHistogram[b]);
  }
  SvgFigure fig(900, 260);
  auto& h = fig.addPanel("tick period histogram — " + title, "period between wake-ups (ms; the last bin: 3 ms or more)", "ticks (log10)");
  SvgFigure::Series bars{"ticks per 10 µs", "#1f77b4", {}, {}};
  for (int b = 0; b < kHistogramBins; ++b) {  // a step outline of the bars
    const double y = s.periodHistogram[b] > 0 ? std::log10(static_cast<double>(s.periodHistogram[b])) : NAN;
    bars.x.push_back(1e3 * b * kHistogramBin), bars.y.push_back(y);
    bars.x.push_back(1e3 * (b + 1) * kHistogramBin), bars.y.push_back(y);
  }
  h.series.push_back(bars);
  auto& p = fig.addPanel("period and compute per tick", "time (s)", "ms");
  std::vector<double> ms, cms;
  for (double x : period) ms.push_back(1e3 * x);
  for (double x : compute) cms.push_back(1e3 * x);
  p.series.push_back({"period", "#1f77b4", t, ms});
  p.series.push_back({"read–compute–send", "#d62728", t, cms});
  fig.write(outDir + "/tick_jitter.svg");
}

/// The board over the network as the loop's target: ticks on the monotonic clock with absolute sleeps
/// (an overrun is counted and the next tick starts at once; over kResyncLag behind, the schedule
/// restarts from now: no back-to-back catch-up), the watchdog fed, the link's health checked.
class OnBoard : public RunTarget {
 public:
  OnBoard(robot::UdpRobot& link, const RunConfig& config, Watchdog& watchdog, double dt)
      : link_(link), config_(config), watchdog_(watchdog), dt_(dt), start_(robot::realtime::now()), previousWake_(start_) {}

  robot::RobotInterface& robot() override { return link_; }

  const TickTiming* waitForTick(long k) override {
    timing_.due = start_ + static_cast<double>(k) * dt_;
    if (robot::realtime::now() < timing_.due) robot::realtime::sleepUntil(timing_.due);
    timing_.wake = robot::realtime::now();
    timing_.period = k > 0 ? timing_.wake - previousWake_ : dt_;
    previousWake_ = timing_.wake;
    return &timing_;
  }

  void afterTick(long k) override {
    timing_.end = robot::realtime::now();
    timing_.sensorAge = link_.sensorAge();
    watchdog_.beat();
    const double t = static_cast<double>(k) * dt_;
    if (link_.linkLost()) {
      throw std::runtime_error("link lost: no valid sensor packet from " + config_.link.boardHost + ":" +
                               std::to_string(config_.link.boardPort) + " for " + std::to_string(1e3 * link_.sensorAge()) +
                               " ms at t = " + std::to_string(t) + " s");
    }
    if (link_.stats().boardTimedOut) {
      throw std::runtime_error("the board reports its command timeout (" + std::to_string(config_.link.commandTimeoutMs) +
                               " ms) at t = " + std::to_string(t) + " s: it damps the motors until a new session");
    }
    if (timing_.end > timing_.due + dt_) ++overruns;
    if (timing_.end - (start_ + static_cast<double>(k + 1) * dt_) > kResyncLag) {
      start_ = timing_.end - static_cast<double>(k + 1) * dt_;
      ++resyncs;
    }
  }

  long overruns = 0, resyncs = 0;

 private:
  robot::UdpRobot& link_;
  const RunConfig& config_;
  Watchdog& watchdog_;
  double dt_, start_, previousWake_;
  TickTiming timing_;
};

/// The ticks' wall-clock timing, kept for the summary's quantiles and the jitter figure (reserved for
/// the whole run: no allocation in the loop).
class TimingRecorder : public TickObserver {
 public:
  explicit TimingRecorder(long ticks) {
    for (auto* v : {&time, &period, &compute, &latency}) v->reserve(static_cast<std::size_t>(ticks) + 1);
  }
  bool onTick(const Tick& tick) override {
    const TickTiming& t = *tick.timing;
    time.push_back(tick.record->time), period.push_back(t.period), compute.push_back(t.end - t.wake);
    latency.push_back(t.wake - t.due);
    return true;
  }
  std::vector<double> time, period, compute, latency;
};

}  // namespace

RunSummary runOnRobot(const RunConfig& config, const std::string& outDir, const std::string& command,
                      const std::function<void(const std::string&)>& progress, const std::atomic<bool>* stop) {
  config.validate();
  std::filesystem::create_directories(outDir);
  robot::config::save(config, outDir + "/config.yaml");
  const robot::Model model = robot::solo12::loadModel();
  const ocp::VelocityProfile profile = config.profile();
  const double duration = config.duration > 0.0 ? config.duration : profile.duration();
  const double dt = config.controller.estimator.dt;
  std::random_device entropy;
  robot::UdpRobot link(config.link, dt, static_cast<std::uint16_t>(entropy() & 0xFFFFu));
  wbc::Controller controller(model, config.controller, profile);  // its MPC thread keeps the normal scheduler
  RunSummary s;
  s.mpc = controller.mpcName();
  s.periodHistogram.assign(kHistogramBins, 0);
  detail::writeMetadata(outDir, command, s.mpc,
                        {"config.yaml", "timeseries.csv", "tick_timing.csv", "mpc.csv", "summary.json",
                         "tick_histogram.csv", "tick_jitter.svg"});
  const long ticks = std::lround((config.controller.hold + duration) / dt);
  detail::TimeseriesWriter series(outDir + "/timeseries.csv", true, outDir + "/tick_timing.csv");
  detail::TrackingMetrics tracking(profile, duration, false);
  TimingRecorder timing(ticks);
  detail::StopWhenDown down(progress, controller);
  if (progress) progress("waiting for the board at " + config.link.boardHost + ":" + std::to_string(config.link.boardPort));
  try {
    link.connect(stop);
    s.realtime = robot::realtime::setUp(config.realtime.lockMemory, config.realtime.priority);
    if (progress) {
      progress("connected (local port " + std::to_string(link.localPort()) + "); memory " +
               (s.realtime.memoryLocked ? "locked" : "not locked") + ", priority " +
               (s.realtime.priority > 0 ? "SCHED_FIFO " + std::to_string(s.realtime.priority) : std::string("normal")) +
               (s.realtime.notes.empty() ? "" : " (" + s.realtime.notes + ")"));
    }
    Watchdog watchdog(link, config.realtime.watchdog);
    OnBoard target(link, config, watchdog, dt);
    detail::ProgressReporter reporter(progress, [&](const Tick& tick) {
      const wbc::TickRecord& r = *tick.record;
      char line[200];
      std::snprintf(line, sizeof line, "t = %5.2f s  est. vx = %+.3f (ref %+.3f) m/s  %s  overruns %ld  board loss %u",
                    r.walkTime, tick.estimated.velocity.x(), r.reference.vx, wbc::toString(r.mode),
                    target.overruns, static_cast<unsigned>(link.stats().boardPacketLoss));
      return std::string(line);
    });
    const LoopResult loop = runTicks(controller, target, ticks, {&series, &tracking, &timing, &down, &reporter}, stop);
    s.ticks = loop.ticks, s.error = loop.error;
    s.overruns = target.overruns, s.resyncs = target.resyncs;
    s.watchdogFired = watchdog.fired();
    s.completed = loop.error.empty() && !down.down() && s.ticks == ticks;
  } catch (const std::exception& e) {
    s.error = e.what();
  }
  for (int i = 0; i < kDisablePackets; ++i) link.sendDisable();  // the board damps from here on
  series.close();
  s.droppedRows = series.dropped();
  s.link = link.stats();
  s.stats = controller.stats();
  s.dampingReason = s.stats.dampingReason;
  WalkSummary walked;
  tracking.finish(walked);
  s.walkedSeconds = walked.walkedSeconds, s.tracking = walked.tracking, s.rmsForward = walked.rmsForward;
  // periods between wake-ups: from the second tick on (the first has none)
  const std::vector<double> measured(timing.period.begin() + std::min<std::size_t>(1, timing.period.size()), timing.period.end());
  for (double p : measured) ++s.periodHistogram[std::min<std::size_t>(kHistogramBins - 1, static_cast<std::size_t>(p / kHistogramBin))];
  s.period = stats(measured), s.compute = stats(timing.compute), s.wakeLatency = stats(timing.latency);
  const detail::SolveStats solve = detail::solveStats(controller.mpcLog());
  s.solveMedian = solve.median, s.solveP99 = solve.p99;
  detail::writeMpcLog(controller.mpcLog(), outDir + "/mpc.csv");
  writeSummary(s, outDir + "/summary.json", command);
  writeTiming(s, timing.time, timing.period, timing.compute, outDir, config.scenario + ", " + s.mpc);
  if (!s.error.empty()) throw std::runtime_error(s.error + " (the run folder " + outDir + " holds what was written)");
  return s;
}

}  // namespace experiments
