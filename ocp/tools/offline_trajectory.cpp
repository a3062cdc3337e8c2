// Plans a whole scenario once with the hard-constraint NLP and writes it as a trajectory file; --help
// lists the options.
#include <cmath>
#include <cstdio>
#include <exception>
#include <optional>
#include <string>

#include "ocp/offline.hpp"
#include "robot/cli.hpp"
#include "robot/realtime.hpp"
#include "robot/robot.hpp"

int main(int argc, char** argv) {
  std::string scenario = "forward", variant = "footsteps", out;
  std::optional<int> prefaultMb;  // empty: by the nodes
  robot::cli::CommandLine cli("solo12_offline_trajectory",
                              "Plans a whole scenario once with the hard-constraint Ipopt NLP and writes trajectory.csv and\n"
                              "metadata.json (walk it in Bullet: solo12_walk --scenario offline --offline-plan DIR/trajectory.csv).");
  cli.option("--scenario", "NAME", "forward | s-curve | stand | turn (default forward)", scenario);
  cli.option("--variant", "NAME", "footsteps | nonlinear | linear (default footsteps)", variant);
  cli.option("--out", "DIR", "output folder (default runs/offline-SCENARIO-VARIANT)", out);
  cli.integer("--prefault-mb", "N", "heap faulted in before planning, in MB (default 0.08 per node; 0: none)", prefaultMb, 0, 65536);
  return robot::cli::run(argc, argv, cli, [&] {
    if (out.empty()) out = "runs/offline-" + scenario + "-" + variant;
    using namespace ocp;
    const robot::Model model = robot::solo12::loadModel();
    const RobotConstants rc = RobotConstants::fromModel(model, robot::solo12::qInit());
    const CentroidalFormulation f(OcpConfig{}, rc, robot::cli::choice<Variant>("--variant", variant));
    const VelocityProfile profile = VelocityProfile::named(scenario);
    const IpoptSettings settings = offlineSettings();
    const int nodes = static_cast<int>(profile.duration() / f.config().dt);
    // The plan's heap (about 80 kB per node, the 500-node plan's peak 40 MB) faulted in first: its first
    // touch, 4 kB per page fault, would otherwise be about 40 % of the plan on this VM.
    const std::size_t prefault = prefaultMb ? static_cast<std::size_t>(*prefaultMb) << 20 : nodes * std::size_t{80} << 10;
    robot::realtime::prefaultHeap(prefault);
    std::printf("planning '%s' (%.1f s, %d nodes) with the %s variant...\n", scenario.c_str(), profile.duration(), nodes,
                variant.c_str());
    const OfflineTrajectory t = planOffline(f, profile, GaitType::Trot, settings, rc.comHeight);
    std::printf("%s after %d iterations, %.2f s%s\n", t.plan.status, t.plan.iterations, t.plan.solveSeconds,
                t.plan.ok ? "; the friction and kinematic constraints hold as hard constraints" : " (no valid plan)");
    writeTrajectory(t, out, cli.command());
    std::printf("wrote %s/trajectory.csv and %s/metadata.json\n", out.c_str(), out.c_str());
    return t.plan.ok ? 0 : 1;
  });
}
