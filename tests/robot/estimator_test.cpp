#include "robot/estimator.hpp"

#include <gtest/gtest.h>

#include "robot/robot.hpp"
#include "support/solo_fixture.hpp"

using namespace robot;

namespace {

using EstimatorTest = SoloTest;
const std::array<bool, 4> kAllStance{true, true, true, true};

SensorData restingSensors(const Matrix3& R) {
  SensorData s;
  s.q = solo12::qInit();
  s.imuOrientation = Eigen::Quaterniond(R);
  s.accelerometer = R.transpose() * Vector3(0, 0, 9.81);
  return s;
}

TEST_F(EstimatorTest, RpyRoundTrip) {
  const Vector3 rpy(0.1, -0.2, 2.5);
  EXPECT_TRUE(rpyFromRotation(rotationFromRpy(rpy)).isApprox(rpy, 1e-12));
}

TEST_F(EstimatorTest, AtRestOnFourFeet) {
  Estimator estimator(model(), EstimatorConfig{});
  const SensorData s = restingSensors(Matrix3::Identity());
  estimator.reset(s, kAllStance);
  for (int k = 0; k < 100; ++k) estimator.update(s, kAllStance);
  const BaseEstimate& e = estimator.estimate();
  EXPECT_LT(e.linearVelocity.norm(), 1e-12);
  EXPECT_NEAR(e.height, solo12::standingConfiguration(model(), solo12::qInit())[2], 1e-12);
  EXPECT_LT(e.rpy.norm(), 1e-12);
}

TEST_F(EstimatorTest, OrientationAndHeightOfATiltedBase) {
  Estimator estimator(model(), EstimatorConfig{});
  const Vector3 rpy(0.05, -0.08, 0.7);
  const Matrix3 R = rotationFromRpy(rpy);
  estimator.reset(restingSensors(R), kAllStance);
  EXPECT_TRUE(estimator.estimate().rpy.isApprox(rpy, 1e-12));
  // the height under the feet from the legs' kinematics, rotated
  Data data(model());
  const ConfigVector q = configuration(model(), Vector3::Zero(), R, solo12::qInit());
  forwardKinematics(model(), data, q);
  double expected = 0.0;
  for (int id : solo12::footFrameIds(model())) expected += (solo12::kFootRadius - data.oMf[id].p.z()) / 4.0;
  EXPECT_NEAR(estimator.estimate().height, expected, 1e-12);
}

TEST_F(EstimatorTest, InFlightTheImuIntegrates) {
  Estimator estimator(model(), EstimatorConfig{});
  SensorData s = restingSensors(Matrix3::Identity());
  estimator.reset(s, kAllStance);
  s.accelerometer.setZero();  // free fall: the accelerometer reads nothing
  const std::array<bool, 4> flight{false, false, false, false};
  for (int k = 0; k < 100; ++k) estimator.update(s, flight);
  EXPECT_TRUE(estimator.estimate().linearVelocityWorld.isApprox(Vector3(0, 0, -9.81 * 0.1), 1e-12));
}

TEST_F(EstimatorTest, LegOdometryRecoversTheBaseVelocity) {
  // The base moves at u (world, no rotation) while the feet's contact points (a radius below the foot
  // centres: the spheres roll) stay put: the joint rates follow from the legs' Jacobians; with alpha = 0
  // the estimate is the odometry alone and must be u exactly.
  EstimatorConfig config;
  config.alpha = 0.0;
  Estimator estimator(model(), config);
  const Vector3 u(0.3, -0.1, 0.05);
  Data data(model());
  const ConfigVector q = configuration(model(), Vector3::Zero(), Matrix3::Identity(), solo12::qInit());
  forwardKinematics(model(), data, q);
  SensorData s = restingSensors(Matrix3::Identity());
  Matrix6X J(6, 18);
  const auto feet = solo12::footFrameIds(model());
  for (int leg = 0; leg < 4; ++leg) {
    frameJacobian(model(), data, feet[leg], ReferenceFrame::LOCAL_WORLD_ALIGNED, J);
    const Eigen::Matrix3d contactJacobian = J.block<3, 3>(0, 6 + 3 * leg) -
                                            skew(Vector3(0, 0, -solo12::kFootRadius)) * J.block<3, 3>(3, 6 + 3 * leg);
    s.v.segment<3>(3 * leg) = contactJacobian.lu().solve(-u);
  }
  estimator.reset(s, kAllStance);
  estimator.update(s, kAllStance);
  EXPECT_TRUE(estimator.estimate().linearVelocity.isApprox(u, 1e-12)) << estimator.estimate().linearVelocity.transpose();
}

TEST_F(EstimatorTest, AFreshTouchdownIsNotTrustedAtOnce) {
  EstimatorConfig config;
  config.alpha = 0.0;
  Estimator estimator(model(), config);
  SensorData s = restingSensors(Matrix3::Identity());
  const std::array<bool, 4> flight{false, false, false, false};
  estimator.reset(s, flight);
  s.v.setConstant(1.0);  // a foot moving relative to the base: odometry would say the base moves
  estimator.update(s, kAllStance);  // touchdown now: within contact_settle_time only the IMU is used
  EXPECT_LT(estimator.estimate().linearVelocity.norm(), 1e-12);
  for (int k = 0; k < 25; ++k) estimator.update(s, kAllStance);
  EXPECT_GT(estimator.estimate().linearVelocity.norm(), 0.01);
}

TEST_F(EstimatorTest, BadConfigIsRefused) {
  EstimatorConfig config;
  config.alpha = 1.5;
  EXPECT_THROW(Estimator(model(), config), config::ConfigError);
}

}  // namespace
