#pragma once
#include <gtest/gtest.h>

#include "ocp/mpc.hpp"
#include "robot/robot.hpp"

/// The Solo-12's centroidal constants, computed once.
inline const ocp::RobotConstants& soloConstants() {
  static const ocp::RobotConstants c = ocp::RobotConstants::fromModel(robot::solo12::loadModel(), robot::solo12::qInit());
  return c;
}

/// The standing CoM height above flat ground at q_init.
inline double soloComHeight() { return soloConstants().comHeight; }

/// Feet under the shoulders on flat ground, for a CoM at (x, y) with heading yaw.
inline ocp::FootVectors feetUnderShoulders(double x, double y, double yaw, double height) {
  ocp::FootVectors feet = ocp::zeroFeet();
  for (int i = 0; i < ocp::kFeet; ++i) {
    const robot::Vector3 s = Eigen::AngleAxisd(yaw, robot::Vector3::UnitZ()) * soloConstants().shoulders[i];
    feet[i] = robot::Vector3(x + s.x(), y + s.y(), height);
  }
  return feet;
}

namespace testing_support {
/// Standing on the feet under the shoulders at the standing CoM height, base velocity vx0 forward, the
/// reference ref: the MPC input of the single-update tests.
inline ocp::MpcInput standingInput(const ocp::Twist2d& ref, double vx0 = 0.0) {
  ocp::MpcInput in;
  in.height = soloComHeight();
  in.x0[2] = in.height;
  in.x0[6] = vx0;
  in.feet = feetUnderShoulders(0, 0, 0, ocp::OcpConfig{}.footholdHeight);
  in.reference = ref;
  in.velocity = robot::Vector3(vx0, 0.0, 0.0);
  return in;
}
}  // namespace testing_support

/// The largest difference between two plans of the same horizon: states, forces and footholds.
inline double planDifference(const ocp::MpcSolution& a, const ocp::MpcSolution& b) {
  double d = 0.0;
  for (std::size_t k = 0; k < a.states.size(); ++k) d = std::max(d, (a.states[k] - b.states[k]).cwiseAbs().maxCoeff());
  for (std::size_t k = 0; k < a.forceTrajectory.size(); ++k) {
    for (int i = 0; i < ocp::kFeet; ++i) {
      d = std::max(d, (a.forceTrajectory[k][i] - b.forceTrajectory[k][i]).cwiseAbs().maxCoeff());
    }
  }
  for (std::size_t k = 0; k < a.footholds.size(); ++k) {
    for (int i = 0; i < ocp::kFeet; ++i) d = std::max(d, (a.footholds[k][i] - b.footholds[k][i]).cwiseAbs().maxCoeff());
  }
  return d;
}
