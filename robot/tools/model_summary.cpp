// Prints what the project knows of the Solo-12: the parsed model and a few derived quantities.
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>

#include "robot/cli.hpp"
#include "robot/robot.hpp"

int main(int argc, char** argv) {
  std::string urdf;
  robot::cli::CommandLine cli("solo12_model_summary",
                              "Prints the parsed Solo-12 model (joints, limits, feet, mass, inertia) of the project's URDF, or of\n"
                              "the given one.");
  cli.positional("MODEL.urdf", "a URDF (default: the project's)", urdf, false);
  return robot::cli::run(argc, argv, cli, [&] {
    using namespace robot;
    const Model model = urdf.empty() ? solo12::loadModel() : solo12::loadModel(urdf);
    Data data(model);
    std::printf("model '%s' from %s\n", model.name.c_str(), model.source.c_str());
    std::printf("nq = %d, nv = %d, bodies = %d, frames = %zu, total mass = %.8f kg\n", model.nq, model.nv,
                model.nbodies(), model.frames.size(), model.mass);
    std::printf("%-8s %-6s %8s %8s %6s %6s\n", "joint", "q idx", "lower", "upper", "v max", "effort");
    for (int j = 0; j < model.njoints(); ++j) {
      std::printf("%-8s %-6d %8.3f %8.3f %6.1f %6.2f\n", model.jointNames[j].c_str(), 7 + j,
                  model.lowerPositionLimit[j], model.upperPositionLimit[j], model.velocityLimit[j],
                  model.effortLimit[j]);
    }
    const ConfigVector q0 = configuration(model, Vector3::Zero(), Matrix3::Identity(), Eigen::VectorXd::Zero(12));
    forwardKinematics(model, data, q0);
    std::printf("feet at q = 0 (base frame):\n");
    for (int id : solo12::footFrameIds(model)) {
      const Vector3 p = data.oMf[id].p;
      std::printf("  %-8s % .5f % .5f % .5f\n", model.frames[id].name.c_str(), p.x(), p.y(), p.z());
    }
    const ConfigVector q = solo12::standingConfiguration(model, solo12::qInit());
    const Matrix3 I = centroidalCompositeInertia(model, data, q);
    std::printf("standing at q_init: base height %.4f m, CoM - base = (% .4f, % .4f, % .4f) m\n", q[2],
                data.com.x() - q[0], data.com.y() - q[1], data.com.z() - q[2]);
    std::cout << "composite inertia about the CoM at q_init (kg m^2):\n" << I << "\n";
    return 0;
  });
}
