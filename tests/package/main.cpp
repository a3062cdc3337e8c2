// An example program on the installed CMake package (copy this folder to start your own): the model from
// the installed URDF (robot), one MPC update by DDP and one by Ipopt (ocp), a short closed-loop walk in
// Bullet (wbc, sim, experiments). Its CMakeLists.txt is all a project needs:
//   find_package(solo12 REQUIRED)
//   target_link_libraries(main PRIVATE solo::experiments)
//   target_compile_definitions(main PRIVATE SOLO12_DATA_DIR="${solo12_DATA_DIR}")
// and main() points the library at the package's data (the URDF, the configs) before anything else.
#include <cstdio>
#include <filesystem>

#include "experiments/walk.hpp"
#include "ocp/ipopt_mpc.hpp"
#include "ocp/mpc.hpp"
#include "robot/robot.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: main OUT_DIR\n");
    return 2;
  }
  robot::solo12::setDataDirectory(SOLO12_DATA_DIR);
  const robot::Model model = robot::solo12::loadModel();
  std::printf("model %s: nq %d, nv %d\n", robot::solo12::defaultUrdfPath().c_str(), model.nq, model.nv);

  const ocp::RobotConstants constants = ocp::RobotConstants::fromModel(model, robot::solo12::qInit());
  const ocp::CentroidalFormulation f(ocp::OcpConfig{}, constants, ocp::Variant::Footsteps);
  ocp::MpcInput in;
  in.height = constants.comHeight;
  in.x0[2] = in.height;
  in.reference = {0.3, 0.0, 0.0};
  for (int i = 0; i < 4; ++i) {
    const robot::Vector3& s = constants.shoulders[i];
    in.feet[i] = robot::Vector3(s.x(), s.y(), f.config().footholdHeight);
  }
  const ocp::GaitSchedule gait(ocp::GaitType::Trot);
  ocp::DdpMpc ddp(f, ocp::DdpSettings{});
  ocp::IpoptMpc ipopt(f, ocp::IpoptSettings{});
  const ocp::MpcSolution a = ddp.update(in, gait), b = ipopt.update(in, gait);
  std::printf("DDP %s in %d iterations, Ipopt %s in %d iterations\n", a.status, a.iterations, b.status, b.iterations);

  experiments::WalkConfig walk;
  walk.scenario = "forward";
  walk.duration = 1.0;
  const experiments::WalkSummary s = experiments::runWalk(walk, argv[1]);
  std::printf("walked %.2f s, fell %d, files in %s: %d\n", s.walkedSeconds, s.fell ? 1 : 0, argv[1],
              std::filesystem::exists(std::string(argv[1]) + "/timeseries.csv") ? 1 : 0);
  return a.ok && b.ok && !s.fell ? 0 : 1;
}
