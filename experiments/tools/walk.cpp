// The main job: a closed-loop walk of the Solo-12 in Bullet, written to a run folder. Command-line
// choices override the config file (defaults: experiments/configs/walk.yaml); --help lists them.
#include <atomic>
#include <csignal>
#include <cstdio>
#include <optional>
#include <string>

#include "experiments/walk.hpp"
#include "robot/cli.hpp"

namespace {
std::atomic<bool> stopRequested{false};
void requestStop(int) { stopRequested = true; }  // the run ends at the next tick, its files complete
}  // namespace

int main(int argc, char** argv) {
  std::string configPath = experiments::configsDirectory() + "/walk.yaml", scenario, variant, solver, offlinePlan, out;
  std::optional<double> duration;
  robot::cli::CommandLine cli(
      "solo12_walk",
      "A closed-loop walk of the Solo-12 in Bullet, written to a run folder (config.yaml, timeseries.csv,\n"
      "mpc.csv, summary.json, velocities.svg, top_view.svg, replay.html).",
      "Command-line choices override the config. Exit status: 0 walked, 1 fell or failed, 2 bad arguments.\n");
  cli.option("--config", "FILE", "a walk config (default " + configPath + "); unknown keys are errors", configPath);
  cli.option("--scenario", "NAME", "forward | s-curve | stand | turn | custom (knots in the config) | offline", scenario);
  cli.option("--variant", "NAME", "linear | nonlinear | footsteps", variant);
  cli.option("--solver", "NAME", "ddp (penalty form) | ipopt (hard constraints, DDP fallback) | al-ddp (augmented Lagrangian, DDP fallback)", solver);
  cli.option("--offline-plan", "CSV", "with --scenario offline: walk this saved plan (solo12_offline_trajectory's "
             "trajectory.csv) instead of planning", offlinePlan);
  cli.number("--duration", "S", "s of walking (default: the config's; 0: the scenario's own)", duration);
  cli.option("--out", "DIR", "the run folder (default runs/walk-SCENARIO-VARIANT-SOLVER)", out);
  return robot::cli::run(argc, argv, cli, [&] {
    using robot::cli::choice;
    auto config = robot::config::load<experiments::WalkConfig>(configPath);
    if (!scenario.empty()) config.scenario = scenario;
    if (!variant.empty()) config.controller.variant = choice<ocp::Variant>("--variant", variant);
    if (!solver.empty()) config.controller.solver = choice<wbc::Solver>("--solver", solver);
    if (!offlinePlan.empty()) config.offlinePlan = offlinePlan;
    if (duration) config.duration = *duration;  // (validated with the config, naming the key)
    const std::string mpc = std::string(robot::config::name(config.controller.variant)) + "-" +
                            robot::config::name(config.controller.solver);
    if (out.empty()) out = "runs/walk-" + config.scenario + "-" + mpc;
    std::printf("walking '%s' with the %s MPC (%s mode); run folder %s\n", config.scenario.c_str(), mpc.c_str(),
                robot::config::name(config.controller.mpcMode), out.c_str());
    std::signal(SIGINT, requestStop);
    std::signal(SIGTERM, requestStop);
    const auto s = experiments::runWalk(
        config, out, cli.command(),
        [](const std::string& line) {
          std::printf("  %s\n", line.c_str());
          std::fflush(stdout);
        },
        &stopRequested);
    std::printf("%s: %s; commanded %s\n", s.mpc.c_str(), s.fell ? "FELL" : "walked", s.commanded.c_str());
    const char* names[3] = {"v_x", "v_y", "w_z"};
    const char* units[3] = {"m/s", "m/s", "rad/s"};
    for (int c = 0; c < 3; ++c) {
      const experiments::ComponentTracking& t = s.tracking[c];
      if (!t.commanded && (c > 0 || s.commanded != "standing still")) continue;
      std::printf("  %s tracking RMS %.3f %s in its hold phase %.1f–%.1f s, %.3f over the walk\n", names[c], t.rmsHold,
                  units[c], t.holdStart, t.holdEnd, t.rmsWalk);
    }
    std::printf("  oscillation (hold phase) v_x ±%.3f m/s, roll ±%.3f, pitch ±%.3f rad; torque p99 %.2f, peak %.2f N·m\n"
                "  MPC median %.2f ms (modelled %.2f ms), p99 %.2f ms; fallbacks: %d DDP, %d shifted; %.1fx real time\n"
                "wrote %s/{config.yaml,timeseries.csv,mpc.csv,summary.json,velocities.svg,top_view.svg,replay.html}\n",
                s.oscillationForward, s.oscillationRoll, s.oscillationPitch, s.torqueP99, s.peakTorque, 1e3 * s.solveMedian,
                1e3 * s.solveModelMedian, 1e3 * s.solveP99, s.stats.ddpFallbacks, s.stats.shiftedFallbacks, s.realTimeFactor,
                out.c_str());
    return s.fell ? 1 : 0;
  });
}
