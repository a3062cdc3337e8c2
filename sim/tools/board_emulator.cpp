// solo12_board_emulator: the Solo-12's master board emulated over UDP, the Bullet simulation paced at
// real time on the board's end of the wire protocol, for solo12_run to talk to; --help lists the options.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "robot/cli.hpp"
#include "robot/estimator.hpp"
#include "robot/realtime.hpp"
#include "robot/solo12.hpp"
#include "sim/board_emulator.hpp"

namespace {
std::atomic<bool> stopRequested{false};
void requestStop(int) { stopRequested = true; }

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1))];
}
}  // namespace

int main(int argc, char** argv) {
  std::string configPath = robot::solo12::dataDirectory() + "/sim/configs/emulator.yaml", out = "runs/board-emulator";
  std::optional<int> port, seed, priority;
  std::optional<double> latencyMs, jitterMs, loss, duration;
  robot::cli::CommandLine cli(
      "solo12_board_emulator",
      "The Solo-12's master board, emulated: the Bullet simulation paced at real time (1 kHz cycles on the\n"
      "monotonic clock) answering the wire protocol (docs/wire-protocol.md) over UDP, with the board's\n"
      "behaviour: the command timeout damps the motors, a bad packet from the controller damps for its cycle,\n"
      "malformed, stale, replayed or foreign packets are refused and counted, never applied.",
      "It prints 'listening on HOST:PORT' when ready. Exit status 0; 1 on an error or a bad value; 2 on a bad\n"
      "argument.\n");
  cli.option("--config", "FILE", "emulator config (default " + configPath + "); unknown keys are errors", configPath);
  cli.integer("--port", "N", "UDP port to listen on (config: port)", port, 0, 65535);
  cli.number("--latency-ms", "X", "one-way delay added to every datagram, each direction", latencyMs);
  cli.number("--jitter-ms", "X", "a further uniform [0, X] ms per datagram", jitterMs);
  cli.number("--loss", "F", "fraction of datagrams dropped, each direction", loss);
  cli.integer("--seed", "N", "of the link's draws", seed, std::numeric_limits<int>::min(), std::numeric_limits<int>::max());
  cli.number("--duration", "S", "stop after S s of board time (default 0: at SIGINT / SIGTERM)", duration);
  cli.integer("--priority", "P", "SCHED_FIFO priority when permitted (default 70; 0: normal scheduler)", priority, 0, 99);
  cli.option("--out", "DIR", "truth.csv (Bullet ground truth every 10 ms) and summary.json (default " + out + ")", out);
  return robot::cli::run(argc, argv, cli, [&] {
    auto config = robot::config::load<sim::BoardConfig>(configPath);
    // (a value given on the command line is checked by the config's validate(), naming its key)
    if (port) config.port = *port;
    if (latencyMs) config.latency = 1e-3 * *latencyMs;
    if (jitterMs) config.jitter = 1e-3 * *jitterMs;
    if (loss) config.loss = *loss;
    if (seed) config.seed = *seed;
    config.validate();
    const double seconds = duration.value_or(0.0);
    if (seconds < 0.0) throw robot::cli::UsageError("--duration " + std::to_string(seconds) + ": must be >= 0 s");
    const int rtPriority = priority.value_or(70);

    std::filesystem::create_directories(out);
    robot::config::save(config, out + "/config.yaml");
    const robot::Model model = robot::solo12::loadModel();
    sim::BoardEmulator board(model, config);
    const robot::realtime::Status rt = robot::realtime::setUp(true, rtPriority);
    std::FILE* truth = std::fopen((out + "/truth.csv").c_str(), "w");
    if (!truth) throw std::runtime_error("cannot write '" + out + "/truth.csv'");
    std::fprintf(truth, "t,state,x,y,z,roll,pitch,yaw,commands_accepted,refused\n");
    std::signal(SIGINT, requestStop);
    std::signal(SIGTERM, requestStop);
    std::printf("listening on %s:%d (latency %.1f ms, jitter %.1f ms, loss %.1f %%)%s%s\n", config.host.c_str(), board.port(),
                1e3 * config.latency, 1e3 * config.jitter, 100.0 * config.loss, rt.notes.empty() ? "" : "; ", rt.notes.c_str());
    std::fflush(stdout);

    // Cycles are paced on an absolute schedule; after a stall the simulation catches up (several cycles
    // back to back, the physics keeping pace with real time), while the board's own clock — the command
    // timeout, the link's delays — is the real time since the start, as on a real board.
    const double dt = config.sim.controlPeriod, t0 = robot::realtime::now();
    double start = t0;
    long k = 0, lateCycles = 0, resyncs = 0;
    std::vector<double> compute;
    compute.reserve(1 << 20);
    sim::BoardState last = board.state();
    while (!stopRequested && (seconds <= 0.0 || k * dt < seconds)) {
      const double target = start + k * dt;
      double now = robot::realtime::now();
      if (now < target) {
        robot::realtime::sleepUntil(target);
      } else if (now - target > 0.05) {  // 50 cycles behind (the machine stalled): resume from now
        start = now - k * dt;
        ++resyncs;
      }
      now = robot::realtime::now();
      board.cycle(now - t0);
      const double end = robot::realtime::now();
      if (end > start + (k + 1) * dt) ++lateCycles;
      if (compute.size() < compute.capacity()) compute.push_back(end - now);
      if (board.state() != last) {
        std::printf("t = %.3f s: %s -> %s\n", k * dt, sim::toString(last), sim::toString(board.state()));
        std::fflush(stdout);
        last = board.state();
      }
      if (k % 10 == 0 && board.state() != sim::BoardState::Idle) {
        const sim::GroundTruth& gt = board.simulation().groundTruth();
        const Eigen::Quaterniond q(gt.q[6], gt.q[3], gt.q[4], gt.q[5]);
        const robot::Vector3 rpy = robot::rpyFromRotation(q.toRotationMatrix());
        std::fprintf(truth, "%.3f,%s,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%ld,%ld\n", k * dt, sim::toString(board.state()), gt.q[0],
                     gt.q[1], gt.q[2], rpy.x(), rpy.y(), rpy.z(), board.stats().commandsAccepted, board.stats().refused.total());
      }
      if (k % 1000 == 0) std::fflush(truth);
      ++k;
    }
    std::fclose(truth);
    const sim::BoardStats& s = board.stats();
    std::FILE* f = std::fopen((out + "/summary.json").c_str(), "w");
    if (!f) throw std::runtime_error("cannot write '" + out + "/summary.json'");
    std::fprintf(f,
                 "{\n  \"board_seconds\": %.3f,\n  \"final_state\": \"%s\",\n  \"cycles\": %ld,\n  \"late_cycles\": %ld,\n"
                 "  \"resyncs\": %ld,\n  \"cycle_compute_s\": {\"median\": %.6f, \"p99\": %.6f, \"max\": %.6f},\n"
                 "  \"memory_locked\": %s,\n  \"priority\": %d,\n"
                 "  \"datagrams_in\": %ld,\n  \"dropped_in\": %ld,\n  \"dropped_out\": %ld,\n  \"commands_accepted\": %ld,\n"
                 "  \"refused\": %s,\n  \"refused_total\": %ld,\n  \"bad_packet_cycles\": %ld,\n  \"sensors_sent\": %ld,\n"
                 "  \"enabled_cycles\": %ld,\n  \"sessions\": %ld,\n  \"packet_loss\": %u,\n  \"timeouts\": %ld,\n"
                 "  \"timeout_latency_s\": %.4f,\n  \"fell\": %s,\n  \"fell_at_s\": %.3f,\n  \"min_height_m\": %.4f\n}\n",
                 k * dt, sim::toString(board.state()), s.cycles, lateCycles, resyncs, percentile(compute, 0.5),
                 percentile(compute, 0.99), compute.empty() ? 0.0 : *std::max_element(compute.begin(), compute.end()),
                 rt.memoryLocked ? "true" : "false", rt.priority, s.datagramsIn, s.droppedIn, s.droppedOut,
                 s.commandsAccepted, s.refused.json().c_str(), s.refused.total(), s.badPacketCycles, s.sensorsSent,
                 s.enabledCycles, s.sessions, static_cast<unsigned>(s.packetLoss), s.timeouts, s.timeoutLatency,
                 s.fell ? "true" : "false", s.fellAt, s.minHeight);
    std::fclose(f);
    std::printf("stopped at t = %.3f s (%s): %ld commands accepted, %ld refused, %ld timeouts%s; wrote %s/{truth.csv,summary.json}\n",
                k * dt, sim::toString(board.state()), s.commandsAccepted, s.refused.total(), s.timeouts,
                s.fell ? ", the robot FELL" : "", out.c_str());
    return 0;
  });
}
