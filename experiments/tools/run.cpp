// solo12_run: the walking controller on the wall clock at 1 kHz against a Solo-12 board (or
// solo12_board_emulator) over UDP, written to a run folder; --help lists the options.
#include <atomic>
#include <csignal>
#include <cstdio>
#include <optional>
#include <string>

#include "experiments/hardware.hpp"
#include "experiments/walk.hpp"
#include "robot/cli.hpp"

namespace {
std::atomic<bool> stopRequested{false};
void requestStop(int) { stopRequested = true; }
}  // namespace

int main(int argc, char** argv) {
  std::string configPath = experiments::configsDirectory() + "/run.yaml", board, scenario, variant, solver, out;
  std::optional<int> localPort;
  std::optional<double> duration;
  robot::cli::CommandLine cli(
      "solo12_run",
      "The walking controller (estimator, MPC in its own thread, WBC, safety, fallback chain) at 1 kHz on the\n"
      "wall clock, talking the wire protocol (docs/wire-protocol.md) over UDP to a Solo-12 board or to\n"
      "solo12_board_emulator. Real-time priority and locked memory when permitted (said when not).",
      "Exit status: 0 the scenario ran to its end, 1 damping, link lost or an error, 2 bad arguments.\n");
  cli.option("--config", "FILE", "a run config (default " + configPath + "); unknown keys are errors", configPath);
  cli.option("--board", "HOST:PORT", "the board's address (config: link.board_host, link.board_port)", board);
  cli.integer("--local-port", "N", "our UDP port (config: link.local_port; 0: any)", localPort, 0, 65535);
  cli.option("--scenario", "NAME", "forward | s-curve | stand | turn | custom (knots in the config)", scenario);
  cli.option("--variant", "NAME", "linear | nonlinear | footsteps", variant);
  cli.option("--solver", "NAME", "ddp | ipopt | al-ddp", solver);
  cli.number("--duration", "S", "s of walking (0: the scenario's own)", duration);
  cli.option("--out", "DIR", "the run folder (default runs/run-SCENARIO-VARIANT-SOLVER)", out);
  return robot::cli::run(argc, argv, cli, [&] {
    using robot::cli::choice;
    auto config = robot::config::load<experiments::RunConfig>(configPath);
    if (!board.empty()) {
      const std::size_t colon = board.rfind(':');
      if (colon == std::string::npos) throw robot::cli::UsageError("--board '" + board + "': expected HOST:PORT");
      config.link.boardHost = board.substr(0, colon);
      config.link.boardPort = robot::cli::CommandLine::toInteger("--board's port", board.substr(colon + 1), 1, 65535);
    }
    if (localPort) config.link.localPort = *localPort;
    if (!scenario.empty()) config.scenario = scenario;
    if (!variant.empty()) config.controller.variant = choice<ocp::Variant>("--variant", variant);
    if (!solver.empty()) config.controller.solver = choice<wbc::Solver>("--solver", solver);
    if (duration) config.duration = *duration;  // (validated with the config, naming the key)
    const std::string mpc = std::string(robot::config::name(config.controller.variant)) + "-" +
                            robot::config::name(config.controller.solver);
    if (out.empty()) out = "runs/run-" + config.scenario + "-" + mpc;
    std::printf("running '%s' with the %s MPC against the board at %s:%d; run folder %s\n", config.scenario.c_str(),
                mpc.c_str(), config.link.boardHost.c_str(), config.link.boardPort, out.c_str());
    std::fflush(stdout);
    std::signal(SIGINT, requestStop);
    std::signal(SIGTERM, requestStop);
    const auto s = experiments::runOnRobot(
        config, out, cli.command(),
        [](const std::string& line) {
          std::printf("  %s\n", line.c_str());
          std::fflush(stdout);
        },
        &stopRequested);
    std::printf("%s: %s after %.2f s of walking; %ld ticks, %ld overruns; period p50 %.3f p99 %.3f max %.3f ms; compute p99 %.3f ms\n"
                "  link: %ld sensor packets, %ld refused, board reports %u commands lost; MPC median %.2f ms, p99 %.2f ms;"
                " fallbacks %d DDP, %d shifted\nwrote %s/{config.yaml,timeseries.csv,tick_timing.csv,mpc.csv,summary.json,tick_histogram.csv,tick_jitter.svg}\n",
                s.mpc.c_str(), s.completed ? "completed" : ("stopped: " + s.dampingReason).c_str(), s.walkedSeconds, s.ticks,
                s.overruns, 1e3 * s.period.p50, 1e3 * s.period.p99, 1e3 * s.period.max, 1e3 * s.compute.p99,
                s.link.sensorPackets, s.link.refused.total(), static_cast<unsigned>(s.link.boardPacketLoss), 1e3 * s.solveMedian,
                1e3 * s.solveP99, s.stats.ddpFallbacks, s.stats.shiftedFallbacks, out.c_str());
    return s.completed ? 0 : 1;
  });
}
