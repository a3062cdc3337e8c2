#include <gtest/gtest.h>

#include <limits>

#include "robot/robot.hpp"
#include "support/numdiff.hpp"
#include "support/solo_fixture.hpp"

using namespace robot;
using testing_support::centralJacobian;

namespace {

using ConfigurationTest = SoloTest;

TEST_F(ConfigurationTest, DifferenceInvertsIntegrate) {
  for (unsigned seed = 0; seed < 10; ++seed) {
    const ConfigVector q = randomQ(seed);
    const Eigen::VectorXd v = randomV(seed + 50);
    const ConfigVector q1 = integrate(model(), q, v);
    EXPECT_NEAR(q1.segment<4>(3).norm(), 1.0, 1e-14);
    EXPECT_TRUE(difference(model(), q, q1).isApprox(v, 1e-10));
    EXPECT_NEAR(difference(model(), q, q).norm(), 0.0, 1e-14);
  }
}

TEST_F(ConfigurationTest, BaseTranslationIsExpressedInTheBaseFrame) {
  const ConfigVector q = randomQ(3);
  Eigen::VectorXd v = Eigen::VectorXd::Zero(18);
  v.head<3>() << 0.1, 0.2, 0.3;
  const ConfigVector q1 = integrate(model(), q, v);
  EXPECT_TRUE((q1.head<3>() - q.head<3>()).isApprox(basePlacement(q).R * v.head<3>(), 1e-14));
}

TEST_F(ConfigurationTest, JacobiansOfIntegrateMatchFiniteDifferences) {
  for (unsigned seed = 0; seed < 5; ++seed) {
    const ConfigVector q = randomQ(seed);
    const Eigen::VectorXd v = randomV(seed + 7);
    const ConfigVector q1 = integrate(model(), q, v);
    const Eigen::MatrixXd dq = centralJacobian(
        [&](int k, double h) {
          const ConfigVector qk = integrate(model(), q, Eigen::VectorXd::Unit(18, k) * h);
          return Eigen::VectorXd(difference(model(), q1, integrate(model(), qk, v)));
        },
        18);
    EXPECT_TRUE(dq.isApprox(dIntegrate(model(), q, v, Argument::First), 1e-8));
    const Eigen::MatrixXd dv = centralJacobian(
        [&](int k, double h) {
          return Eigen::VectorXd(difference(model(), q1, integrate(model(), q, v + Eigen::VectorXd::Unit(18, k) * h)));
        },
        18);
    EXPECT_TRUE(dv.isApprox(dIntegrate(model(), q, v, Argument::Second), 1e-8));
  }
}

TEST_F(ConfigurationTest, JacobiansOfDifferenceMatchFiniteDifferences) {
  for (unsigned seed = 0; seed < 5; ++seed) {
    const ConfigVector q0 = randomQ(seed);
    const ConfigVector q1 = integrate(model(), q0, randomV(seed + 9));
    const Eigen::MatrixXd d0 = centralJacobian(
        [&](int k, double h) {
          return Eigen::VectorXd(difference(model(), integrate(model(), q0, Eigen::VectorXd::Unit(18, k) * h), q1));
        },
        18);
    EXPECT_TRUE(d0.isApprox(dDifference(model(), q0, q1, Argument::First), 1e-8));
    const Eigen::MatrixXd d1 = centralJacobian(
        [&](int k, double h) {
          return Eigen::VectorXd(difference(model(), q0, integrate(model(), q1, Eigen::VectorXd::Unit(18, k) * h)));
        },
        18);
    EXPECT_TRUE(d1.isApprox(dDifference(model(), q0, q1, Argument::Second), 1e-8));
  }
}

std::string checkMessage(const Model& m, const ConfigVector& q) {
  try {
    checkConfiguration(m, q);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return {};
}

TEST_F(ConfigurationTest, BadConfigurationsAreNamed) {
  ConfigVector q = randomQ(1);
  EXPECT_EQ(checkMessage(model(), q), "");
  q[12] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(checkMessage(model(), q).find("q[12] is nan"), std::string::npos) << checkMessage(model(), q);
  q = randomQ(1);
  q.segment<4>(3) *= 1.1;
  EXPECT_NE(checkMessage(model(), q).find("quaternion"), std::string::npos);
  EXPECT_NE(checkMessage(model(), ConfigVector::Zero(12)).find("nq = 19"), std::string::npos);
  Eigen::VectorXd v = Eigen::VectorXd::Zero(18);
  v[3] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(checkTangent(model(), v, "velocity"), std::invalid_argument);
}

TEST_F(ConfigurationTest, StandingConfigurationPutsTheFeetOnTheGround) {
  const ConfigVector q = solo12::standingConfiguration(model(), solo12::qInit());
  Data data(model());
  forwardKinematics(model(), data, q);
  for (int id : solo12::footFrameIds(model())) EXPECT_NEAR(data.oMf[id].p.z(), solo12::kFootRadius, 1e-12);
  EXPECT_NEAR(q[2] - solo12::kFootRadius, 0.2176, 5e-4);  // base height above the feet (spec: about 0.2176 m)
}

}  // namespace
