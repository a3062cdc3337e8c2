// solo12_run: the walking controller on the wall clock at 1 kHz against a Solo-12 board (or
// solo12_board_emulator) over UDP, written to a run folder.
//   solo12_run [--config FILE] [--board HOST:PORT] [--local-port N] [--scenario NAME] [--solver ddp|ipopt]
//              [--variant NAME] [--duration S] [--out DIR]
#include <atomic>
#include <csignal>
#include <cstdio>
#include <exception>
#include <string>

#include "experiments/hardware.hpp"
#include "experiments/walk.hpp"

namespace {
std::atomic<bool> stopRequested{false};
void requestStop(int) { stopRequested = true; }
const char* kUsage =
    "usage: %s [--config FILE] [--board HOST:PORT] [--local-port N] [--scenario NAME] [--variant NAME]\n"
    "          [--solver ddp|ipopt] [--duration S] [--out DIR]\n";
}  // namespace

int main(int argc, char** argv) {
  std::string configPath = experiments::configsDirectory() + "/run.yaml", board, localPort, scenario, variant, solver,
              duration, out;
  std::string command;
  for (int i = 0; i < argc; ++i) command += (i ? " " : "") + std::string(argv[i]);
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::printf(kUsage, argv[0]);
      std::printf(
          "The walking controller (estimator, MPC in its own thread, WBC, safety, fallback chain) at 1 kHz on the\n"
          "wall clock, talking the wire protocol (docs/wire-protocol.md) over UDP to a Solo-12 board or to\n"
          "solo12_board_emulator. Real-time priority and locked memory when permitted (said when not).\n"
          "  --config FILE      a run config (default %s/run.yaml); unknown keys are errors\n"
          "  --board HOST:PORT  the board's address (config: link.board_host, link.board_port)\n"
          "  --local-port N     our UDP port (config: link.local_port; 0: any)\n"
          "  --scenario NAME    forward | s-curve | stand | turn | custom (knots in the config)\n"
          "  --variant NAME     linear | nonlinear | footsteps\n"
          "  --solver NAME      ddp | ipopt\n"
          "  --duration S       s of walking (0: the scenario's own)\n"
          "  --out DIR          the run folder (default runs/run-SCENARIO-VARIANT-SOLVER)\n"
          "Exit status: 0 the scenario ran to its end, 1 damping, link lost or an error, 2 bad arguments.\n",
          experiments::configsDirectory().c_str());
      return 0;
    }
    std::string* target = a == "--config" ? &configPath : a == "--board" ? &board : a == "--local-port" ? &localPort
                        : a == "--scenario" ? &scenario : a == "--variant" ? &variant : a == "--solver" ? &solver
                        : a == "--duration" ? &duration : a == "--out" ? &out : nullptr;
    if (!target || i + 1 >= argc) {
      std::fprintf(stderr, kUsage, argv[0]);
      std::fprintf(stderr, "(unknown or incomplete argument '%s'; --help for more)\n", a.c_str());
      return 2;
    }
    *target = argv[++i];
  }
  try {
    auto config = robot::config::load<experiments::RunConfig>(configPath);
    const auto number = robot::config::commandLineNumber;
    if (!board.empty()) {
      const std::size_t colon = board.rfind(':');
      if (colon == std::string::npos) throw robot::config::ConfigError("--board '" + board + "': expected HOST:PORT");
      config.link.boardHost = board.substr(0, colon);
      config.link.boardPort = static_cast<int>(number("--board's port", board.substr(colon + 1)));
    }
    if (!localPort.empty()) config.link.localPort = static_cast<int>(number("--local-port", localPort));
    if (!scenario.empty()) config.scenario = scenario;
    if (!variant.empty()) config.controller.variant = variant;
    if (!solver.empty()) config.controller.solver = solver;
    if (!duration.empty()) config.duration = number("--duration", duration);
    if (out.empty()) out = "runs/run-" + config.scenario + "-" + config.controller.variant + "-" + config.controller.solver;
    std::printf("running '%s' with the %s-%s MPC against the board at %s:%d; run folder %s\n", config.scenario.c_str(),
                config.controller.variant.c_str(), config.controller.solver.c_str(), config.link.boardHost.c_str(),
                config.link.boardPort, out.c_str());
    std::fflush(stdout);
    std::signal(SIGINT, requestStop);
    std::signal(SIGTERM, requestStop);
    const auto s = experiments::runOnRobot(
        config, out, command,
        [](const std::string& line) {
          std::printf("  %s\n", line.c_str());
          std::fflush(stdout);
        },
        &stopRequested);
    std::printf("%s: %s after %.2f s of walking; %ld ticks, %ld overruns; period p50 %.3f p99 %.3f max %.3f ms; compute p99 %.3f ms\n"
                "  link: %ld sensor packets, %ld refused, board reports %u commands lost; MPC median %.2f ms, p99 %.2f ms;"
                " fallbacks %d DDP, %d shifted\nwrote %s/{config.yaml,timeseries.csv,mpc.csv,summary.json,tick_timing.csv,tick_jitter.svg}\n",
                s.mpc.c_str(), s.completed ? "completed" : ("stopped: " + s.dampingReason).c_str(), s.walkedSeconds, s.ticks,
                s.overruns, 1e3 * s.period.p50, 1e3 * s.period.p99, 1e3 * s.period.max, 1e3 * s.compute.p99,
                s.link.sensorPackets, s.link.refused.total(), static_cast<unsigned>(s.link.boardPacketLoss), 1e3 * s.solveMedian,
                1e3 * s.solveP99, s.stats.ddpFallbacks, s.stats.shiftedFallbacks, out.c_str());
    return s.completed ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
