#include "robot/statics.hpp"

#include <gtest/gtest.h>

#include "robot/robot.hpp"
#include "support/solo_fixture.hpp"

using namespace robot;

namespace {

using StaticsTest = SoloTest;

TEST_F(StaticsTest, FourFeetCarryTheWeight) {
  Data data(model());
  const ConfigVector q = solo12::standingConfiguration(model(), solo12::qInit());
  const auto feet = solo12::footFrameIds(model());
  const StaticEquilibrium eq = staticEquilibrium(model(), data, q, {feet.begin(), feet.end()});
  Vector3 sum = Vector3::Zero();
  for (int i = 0; i < 4; ++i) sum += eq.forces.segment<3>(3 * i);
  EXPECT_TRUE(sum.isApprox(Vector3(0, 0, model().mass * 9.81), 1e-10));
  // left/right symmetric; the hind legs carry more (the CoM is 18 mm behind the base centre)
  EXPECT_NEAR(eq.forces[2], eq.forces[5], 1e-9);
  EXPECT_GT(eq.forces[8], eq.forces[2]);
  // the generalised balance g = [0; τ] + Jcᵀ f holds
  Eigen::VectorXd generalised = Eigen::VectorXd::Zero(18);
  generalised.tail<12>() = eq.tau;
  forwardKinematics(model(), data, q);
  Matrix6X J(6, 18);
  for (int i = 0; i < 4; ++i) {
    frameJacobian(model(), data, feet[i], ReferenceFrame::LOCAL_WORLD_ALIGNED, J);
    generalised += J.topRows<3>().transpose() * eq.forces.segment<3>(3 * i);
  }
  EXPECT_TRUE(generalised.isApprox(gravityTerm(model(), data, q), 1e-10));
  EXPECT_LT(eq.tau.cwiseAbs().maxCoeff(), 1.0);  // well within the 2.5 N·m of the motors
  EXPECT_TRUE(solo12::standingTorques(model(), solo12::qInit()).isApprox(eq.tau, 1e-14));
}

TEST_F(StaticsTest, NoContactIsAnError) {
  Data data(model());
  EXPECT_THROW(staticEquilibrium(model(), data, randomQ(1), {}), std::invalid_argument);
}

}  // namespace
