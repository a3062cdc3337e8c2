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
#include "run_folder.hpp"

namespace experiments {

using robot::Vector3;

void RunConfig::validate() const {
  using robot::config::require;
  validateScenario(scenario, knots, timeScale);
  require(duration >= 0.0 && duration <= 3600.0, "duration", duration, "in [0, 3600] s");
  require(controller.mpcMode == "thread", "controller.mpc_mode", controller.mpcMode,
          "'thread' on the wall clock (a solve never runs inside the 1 kHz tick)");
  require(controller.timing == "wall", "controller.timing", controller.timing, "'wall' (a real-time run)");
  controller.validate();
  link.validate();
  realtime.validate();
}

ocp::VelocityProfile RunConfig::profile() const { return scenarioProfile(scenario, knots, timeScale); }

namespace {

/// One tick of the time series, handed from the control thread to the logging thread.
struct Row {
  double t, walkT, period, wakeLatency, compute, sensorAge;
  wbc::Mode mode;
  int planAge;
  std::array<double, 3> reference, velocity, position, rpy;  // heading frame (v_x, v_y, ω_z); odometry frame
  std::array<bool, 4> contacts;
  std::array<float, 12> q, qCommand, tauFeedForward;
};

/// A single-producer single-consumer ring: the control thread pushes without locking or allocating
/// (a full ring drops the row and counts it); the logging thread writes the CSV and flushes every second.
class TimeseriesWriter {
 public:
  explicit TimeseriesWriter(const std::string& path) : file_(path), rows_(kCapacity) {
    std::fprintf(file_.get(), "t,walk_t,mode,ref_vx,ref_vy,ref_wz,est_vx,est_vy,est_wz,est_x,est_y,est_z,roll,pitch,yaw,"
                              "plan_age,contact_FL,contact_FR,contact_HL,contact_HR,period_s,wake_latency_s,compute_s,sensor_age_s");
    for (const char* what : {"q", "q_cmd", "tau_ff"}) {
      for (int j = 0; j < 12; ++j) std::fprintf(file_.get(), ",%s_%d", what, j);
    }
    std::fprintf(file_.get(), "\n");
    thread_ = std::thread([this] { run(); });
  }
  ~TimeseriesWriter() { close(); }

  void push(const Row& r) {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_.load(std::memory_order_acquire) >= kCapacity) {
      ++dropped_;
      return;
    }
    rows_[head % kCapacity] = r;
    head_.store(head + 1, std::memory_order_release);
  }
  void close() {
    if (!thread_.joinable()) return;
    done_ = true;
    thread_.join();
    file_.flush();
  }
  long dropped() const { return dropped_; }

 private:
  static constexpr std::size_t kCapacity = 8192;  // 8 s of ticks

  void run() {
    double lastFlush = robot::realtime::now();
    for (;;) {
      const bool last = done_.load();
      const std::size_t head = head_.load(std::memory_order_acquire);
      for (std::size_t i = tail_.load(std::memory_order_relaxed); i < head; ++i) {
        write(rows_[i % kCapacity]);
        tail_.store(i + 1, std::memory_order_release);
      }
      if (last) return;
      if (robot::realtime::now() - lastFlush > 1.0) file_.flush(), lastFlush = robot::realtime::now();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  void write(const Row& r) {
    std::FILE* f = file_.get();
    std::fprintf(f, "%.4f,%.4f,%s,%.4f,%.4f,%.4f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%d", r.t, r.walkT,
                 wbc::toString(r.mode), r.reference[0], r.reference[1], r.reference[2], r.velocity[0], r.velocity[1],
                 r.velocity[2], r.position[0], r.position[1], r.position[2], r.rpy[0], r.rpy[1], r.rpy[2], r.planAge);
    for (bool c : r.contacts) std::fprintf(f, ",%d", c ? 1 : 0);
    std::fprintf(f, ",%.7f,%.7f,%.7f,%.5f", r.period, r.wakeLatency, r.compute, r.sensorAge);
    for (const auto* j : {&r.q, &r.qCommand, &r.tauFeedForward}) {
      for (float x : *j) std::fprintf(f, ",%.5f", static_cast<double>(x));
    }
    std::fprintf(f, "\n");
  }

  detail::File file_;
  std::vector<Row> rows_;
  std::atomic<std::size_t> head_{0}, tail_{0};
  std::atomic<bool> done_{false};
  long dropped_ = 0;
  std::thread thread_;
};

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
  const auto& st = s.stats;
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
               "  \"watchdog_fired\": %ld,\n  \"dropped_rows\": %ld,\n  \"rms_forward_estimated_mps\": %.5f,\n"
               "  \"solve_s\": {\"median\": %.6f, \"p99\": %.6f},\n  \"mpc_updates\": %d,\n"
               "  \"fallbacks\": {\"primary_failures\": %d, \"late\": %d, \"ddp\": %d, \"shifted\": %d, \"exhausted\": %d, "
               "\"skipped\": %d, \"first_plan_ticks\": %d},\n  \"qp_failures\": %d\n}\n",
               detail::quote(s.mpc).c_str(), detail::quote(command).c_str(), s.completed ? "true" : "false",
               s.error.empty() ? "null" : detail::quote(s.error).c_str(), detail::quote(s.dampingReason).c_str(),
               s.walkedSeconds, s.ticks, s.overruns, s.resyncs, timing(s.period).c_str(), timing(s.wakeLatency).c_str(),
               timing(s.compute).c_str(), s.realtime.memoryLocked ? "true" : "false", s.realtime.priority,
               detail::quote(s.realtime.notes).c_str(), l.sensorPackets, l.readsWithoutNew, l.commandsSent, l.sendFailures,
               l.refused.json().c_str(), l.refused.total(), l.longestGap, static_cast<unsigned>(l.boardPacketLoss),
               static_cast<unsigned>(l.boardLastCommand), l.boardTimedOut ? "true" : "false", s.watchdogFired, s.droppedRows,
               s.rmsForward, s.solveMedian, s.solveP99, st.mpcUpdates, st.primaryFailures, st.lateSolves, st.ddpFallbacks,
               st.shiftedFallbacks, st.planExhausted, st.skippedUpdates, st.firstPlanTicks, st.qpFailures);
}

void writeTiming(const RunSummary& s, const std::vector<double>& t, const std::vector<double>& period,
                 const std::vector<double>& compute, const std::string& outDir, const std::string& title) {
  {
    detail::File f(outDir + "/tick_timing.csv");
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
                        {"config.yaml", "timeseries.csv", "mpc.csv", "summary.json", "tick_timing.csv", "tick_jitter.svg"});
  TimeseriesWriter series(outDir + "/timeseries.csv");
  const long ticks = std::lround((config.controller.hold + duration) / dt);
  std::vector<double> tickTime, period, compute, latency;
  for (auto* v : {&tickTime, &period, &compute, &latency}) v->reserve(static_cast<std::size_t>(ticks) + 1);
  double sumSquared = 0.0;
  long walkTicks = 0;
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
    double start = robot::realtime::now(), previousWake = start;
    for (long k = 0; k < ticks; ++k) {
      const double due = start + static_cast<double>(k) * dt;
      if (robot::realtime::now() < due) robot::realtime::sleepUntil(due);
      const double wake = robot::realtime::now();
      if (stop && stop->load()) throw std::runtime_error("interrupted at t = " + std::to_string(k * dt) + " s");
      controller.step(link);
      const double end = robot::realtime::now();
      watchdog.beat();
      if (link.linkLost()) {
        throw std::runtime_error("link lost: no valid sensor packet from " + config.link.boardHost + ":" +
                                 std::to_string(config.link.boardPort) + " for " + std::to_string(1e3 * link.sensorAge()) +
                                 " ms at t = " + std::to_string(k * dt) + " s");
      }
      if (link.stats().boardTimedOut) {
        throw std::runtime_error("the board reports its command timeout (" + std::to_string(config.link.commandTimeoutMs) +
                                 " ms) at t = " + std::to_string(k * dt) + " s: it damps the motors until a new session");
      }
      const wbc::TickRecord& r = controller.record();
      Row row;
      row.t = r.time, row.walkT = r.walkTime, row.mode = r.mode, row.planAge = r.planAge;
      row.period = k > 0 ? wake - previousWake : dt;
      row.wakeLatency = wake - due, row.compute = end - wake, row.sensorAge = link.sensorAge();
      const robot::BaseEstimate& e = r.estimate;
      const robot::Matrix3 R = e.orientation.toRotationMatrix();
      const Vector3 v = detail::headingVelocity(R, e.linearVelocityWorld, R * e.angularVelocity);
      row.reference = {r.reference.vx, r.reference.vy, r.reference.wz};
      row.velocity = {v.x(), v.y(), v.z()};
      row.position = {e.q[0], e.q[1], e.q[2]};
      row.rpy = {e.rpy.x(), e.rpy.y(), e.rpy.z()};
      row.contacts = r.contacts;
      for (int j = 0; j < 12; ++j) {
        row.q[j] = static_cast<float>(e.q[7 + j]), row.qCommand[j] = static_cast<float>(r.command.q[j]);
        row.tauFeedForward[j] = static_cast<float>(r.command.tau[j]);
      }
      series.push(row);
      tickTime.push_back(r.time), period.push_back(row.period), compute.push_back(row.compute), latency.push_back(row.wakeLatency);
      if (end > due + dt) ++s.overruns;
      previousWake = wake;
      ++s.ticks;
      if (r.mode == wbc::Mode::Walk || (r.mode == wbc::Mode::Hold && r.walkTime >= 0.0)) {
        s.walkedSeconds = r.walkTime + dt;
        sumSquared += (row.velocity[0] - r.reference.vx) * (row.velocity[0] - r.reference.vx);
        ++walkTicks;
      }
      if (r.mode == wbc::Mode::Damping) {
        s.dampingReason = controller.stats().dampingReason;
        if (progress) progress("damping at t = " + std::to_string(r.time) + " s: " + s.dampingReason);
        break;
      }
      if (end - (start + static_cast<double>(k + 1) * dt) > 0.05) {  // over 50 ticks behind: restart the schedule
        start = end - static_cast<double>(k + 1) * dt;
        ++s.resyncs;
      }
      if (progress && (k + 1) % std::lround(1.0 / dt) == 0) {
        char line[200];
        std::snprintf(line, sizeof line, "t = %5.2f s  est. vx = %+.3f (ref %+.3f) m/s  %s  overruns %ld  board loss %u",
                      r.walkTime, row.velocity[0], r.reference.vx, wbc::toString(r.mode), s.overruns,
                      static_cast<unsigned>(link.stats().boardPacketLoss));
        progress(line);
      }
    }
    s.watchdogFired = watchdog.fired();
    s.completed = s.dampingReason.empty() && s.ticks == ticks;
  } catch (const std::exception& e) {
    s.error = e.what();
  }
  for (int i = 0; i < 5; ++i) link.sendDisable();  // the board damps from here on
  series.close();
  s.droppedRows = series.dropped();
  s.link = link.stats();
  s.stats = controller.stats();
  if (s.dampingReason.empty()) s.dampingReason = s.stats.dampingReason;
  // periods between wake-ups: from the second tick on (the first has none)
  const std::vector<double> measured(period.begin() + std::min<std::size_t>(1, period.size()), period.end());
  for (double p : measured) ++s.periodHistogram[std::min<std::size_t>(kHistogramBins - 1, static_cast<std::size_t>(p / kHistogramBin))];
  s.period = stats(measured), s.compute = stats(compute), s.wakeLatency = stats(latency);
  s.rmsForward = walkTicks > 0 ? std::sqrt(sumSquared / static_cast<double>(walkTicks)) : 0.0;
  std::vector<double> solve;
  for (const wbc::MpcRecord& m : controller.mpcLog()) solve.push_back(m.primarySeconds);
  s.solveMedian = detail::percentile(solve, 0.5), s.solveP99 = detail::percentile(solve, 0.99);
  detail::writeMpcLog(controller.mpcLog(), outDir + "/mpc.csv");
  writeSummary(s, outDir + "/summary.json", command);
  writeTiming(s, tickTime, period, compute, outDir, config.scenario + ", " + s.mpc);
  if (!s.error.empty()) throw std::runtime_error(s.error + " (the run folder " + outDir + " holds what was written)");
  return s;
}

}  // namespace experiments
