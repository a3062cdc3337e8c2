// Plans a whole scenario once with the hard-constraint NLP and writes it as a trajectory file.
//   solo12_offline_trajectory [--scenario forward|s-curve|stand] [--variant footsteps|nonlinear|linear]
//                             [--out DIR] [--prefault-mb N]
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>

#include "ocp/offline.hpp"
#include "robot/config.hpp"
#include "robot/realtime.hpp"
#include "robot/robot.hpp"

int main(int argc, char** argv) {
  std::string scenario = "forward", variant = "footsteps", out, prefaultMb;  // (prefault: by the nodes if empty)
  std::string command;
  for (int i = 0; i < argc; ++i) command += (i ? " " : "") + std::string(argv[i]);
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::printf("usage: %s [--scenario NAME] [--variant NAME] [--out DIR] [--prefault-mb N]\n"
                  "Plans a whole scenario once with the hard-constraint Ipopt NLP and writes trajectory.csv and\n"
                  "metadata.json.\n"
                  "  --scenario NAME   forward | s-curve | stand | turn (default forward)\n"
                  "  --variant NAME    footsteps | nonlinear | linear (default footsteps)\n"
                  "  --out DIR         output folder (default runs/offline-SCENARIO-VARIANT)\n"
                  "  --prefault-mb N   heap faulted in before planning, in MB (default 0.08 per node; 0: none)\n",
                  argv[0]);
      return 0;
    }
    if ((a == "--scenario" || a == "--variant" || a == "--out" || a == "--prefault-mb") && i + 1 < argc) {
      (a == "--scenario" ? scenario : a == "--variant" ? variant : a == "--out" ? out : prefaultMb) = argv[++i];
    } else {
      std::fprintf(stderr, "usage: %s [--scenario NAME] [--variant NAME] [--out DIR] [--prefault-mb N]\n(unknown argument '%s'; --help for more)\n", argv[0],
                   a.c_str());
      return 2;
    }
  }
  if (out.empty()) out = "runs/offline-" + scenario + "-" + variant;
  try {
    using namespace ocp;
    const robot::Model model = robot::solo12::loadModel();
    const RobotConstants rc = RobotConstants::fromModel(model, robot::solo12::qInit());
    const CentroidalFormulation f(OcpConfig{}, rc, parseVariant(variant));
    const VelocityProfile profile = VelocityProfile::named(scenario);
    const IpoptSettings settings = offlineSettings();
    const int nodes = static_cast<int>(profile.duration() / f.config().dt);
    // The plan's heap (about 80 kB per node, the 500-node plan's peak 40 MB) faulted in first: its first
    // touch, 4 kB per page fault, would otherwise be about 40 % of the plan on this VM.
    std::size_t prefault = nodes * std::size_t{80} << 10;
    if (!prefaultMb.empty()) {
      const double mb = robot::config::commandLineNumber("--prefault-mb", prefaultMb);
      if (!(mb >= 0.0 && mb <= 65536.0 && mb == std::floor(mb))) {
        throw robot::config::ConfigError("--prefault-mb " + prefaultMb + ": must be a whole number of MB in [0, 65536]");
      }
      prefault = static_cast<std::size_t>(mb) << 20;
    }
    robot::realtime::prefaultHeap(prefault);
    std::printf("planning '%s' (%.1f s, %d nodes) with the %s variant...\n", scenario.c_str(), profile.duration(), nodes,
                variant.c_str());
    const OfflineTrajectory t = planOffline(f, profile, GaitType::Trot, settings, rc.comHeight);
    std::printf("%s after %d iterations, %.2f s%s\n", t.plan.status, t.plan.iterations, t.plan.solveSeconds,
                t.plan.ok ? "; the friction and kinematic constraints hold as hard constraints" : " (no valid plan)");
    writeTrajectory(t, out, command);
    std::printf("wrote %s/trajectory.csv and %s/metadata.json\n", out.c_str(), out.c_str());
    return t.plan.ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
