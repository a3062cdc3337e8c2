#include <gtest/gtest.h>

#include "robot/robot.hpp"
#include "support/numdiff.hpp"
#include "support/solo_fixture.hpp"

using namespace robot;
using testing_support::centralJacobian;

namespace {

using KinematicsTest = SoloTest;

ConfigVector along(const Model& m, const ConfigVector& q, const Eigen::VectorXd& dir, double h) {
  return integrate(m, q, dir * h);
}

TEST_F(KinematicsTest, FeetAtZeroConfiguration) {
  Data data(model());
  const ConfigVector q = configuration(model(), Vector3::Zero(), Matrix3::Identity(), Eigen::VectorXd::Zero(12));
  forwardKinematics(model(), data, q);
  const auto feet = solo12::footFrameIds(model());
  const double sx[] = {1, 1, -1, -1}, sy[] = {1, -1, 1, -1};
  for (int leg = 0; leg < 4; ++leg) {
    EXPECT_TRUE(data.oMf[feet[leg]].p.isApprox(Vector3(0.1946 * sx[leg], 0.14695 * sy[leg], -0.32), 1e-12))
        << solo12::kLegNames[leg] << ": " << data.oMf[feet[leg]].p.transpose();
  }
  // the shoulder frames sit at the HAA joints
  const auto shoulders = solo12::shoulderFrameIds(model());
  EXPECT_TRUE(data.oMf[shoulders[0]].p.isApprox(Vector3(0.1946, 0.0875, 0.0)));
}

TEST_F(KinematicsTest, BaseFrameFollowsTheConfiguration) {
  Data data(model());
  const ConfigVector q = randomQ(1);
  forwardKinematics(model(), data, q);
  const SE3 base = basePlacement(q);
  EXPECT_TRUE(data.oMf[model().frameId("base_link")].R.isApprox(base.R));
  EXPECT_TRUE(data.oMf[model().frameId("base_link")].p.isApprox(q.head<3>()));
}

TEST_F(KinematicsTest, FrameJacobiansMatchFiniteDifferences) {
  Data data(model()), probe(model());
  for (unsigned seed = 0; seed < 5; ++seed) {
    const ConfigVector q = randomQ(seed);
    forwardKinematics(model(), data, q);
    for (int id : {model().frameId("FL_FOOT"), model().frameId("HR_FOOT"), model().frameId("FR_UPPER_LEG"),
                   model().frameId("base_link")}) {
      const SE3 M0 = data.oMf[id];
      auto perturbed = [&](int k, double h) {
        forwardKinematics(model(), probe, along(model(), q, Eigen::VectorXd::Unit(model().nv, k), 1.0 * h));
        return probe.oMf[id];
      };
      Matrix6X J(6, model().nv);
      frameJacobian(model(), data, id, ReferenceFrame::LOCAL, J);
      const Eigen::MatrixXd local =
          centralJacobian([&](int k, double h) { return Eigen::VectorXd(log6(M0.inverse() * perturbed(k, h))); }, 18);
      EXPECT_TRUE(local.isApprox(J, 1e-8)) << model().frames[id].name << "\n" << local << "\n\n" << J;
      frameJacobian(model(), data, id, ReferenceFrame::WORLD, J);
      const Eigen::MatrixXd world =
          centralJacobian([&](int k, double h) { return Eigen::VectorXd(log6(perturbed(k, h) * M0.inverse())); }, 18);
      EXPECT_TRUE(world.isApprox(J, 1e-8)) << model().frames[id].name;
      frameJacobian(model(), data, id, ReferenceFrame::LOCAL_WORLD_ALIGNED, J);
      const Eigen::MatrixXd aligned = centralJacobian(
          [&](int k, double h) {
            const SE3 M = perturbed(k, h);
            Eigen::VectorXd d(6);
            d << M.p - M0.p, log3(M.R * M0.R.transpose());
            return d;
          },
          18);
      EXPECT_TRUE(aligned.isApprox(J, 1e-8)) << model().frames[id].name;
    }
  }
}

TEST_F(KinematicsTest, FrameVelocityIsJacobianTimesV) {
  Data data(model());
  const ConfigVector q = randomQ(2);
  const Eigen::VectorXd v = randomV(3);
  forwardKinematics(model(), data, q, v);
  Matrix6X J(6, model().nv);
  for (int id = 0; id < static_cast<int>(model().frames.size()); ++id) {
    for (ReferenceFrame rf : {ReferenceFrame::LOCAL, ReferenceFrame::WORLD, ReferenceFrame::LOCAL_WORLD_ALIGNED}) {
      frameJacobian(model(), data, id, rf, J);
      EXPECT_TRUE(frameVelocity(model(), data, id, rf).toVector().isApprox(J * v, 1e-12)) << model().frames[id].name;
    }
  }
}

TEST_F(KinematicsTest, DriftIsTheTimeDerivativeOfJacobianTimesV) {
  Data data(model()), probe(model());
  Matrix6X Jp(6, model().nv), Jm(6, model().nv);
  for (unsigned seed = 0; seed < 5; ++seed) {
    const ConfigVector q = randomQ(10 + seed);
    const Eigen::VectorXd v = randomV(20 + seed);
    forwardKinematics(model(), data, q, v, Eigen::VectorXd::Zero(model().nv));
    const double h = testing_support::centralStep();
    for (int id : solo12::footFrameIds(model())) {
      forwardKinematics(model(), probe, along(model(), q, v, h));
      frameJacobian(model(), probe, id, ReferenceFrame::LOCAL_WORLD_ALIGNED, Jp);
      forwardKinematics(model(), probe, along(model(), q, v, -h));
      frameJacobian(model(), probe, id, ReferenceFrame::LOCAL_WORLD_ALIGNED, Jm);
      const Vector6 numeric = (Jp - Jm) * v / (2 * h);
      const Vector6 drift = frameClassicalAcceleration(model(), data, id, ReferenceFrame::LOCAL_WORLD_ALIGNED).toVector();
      EXPECT_TRUE(numeric.isApprox(drift, 1e-7)) << numeric.transpose() << "\n" << drift.transpose();
      const Motion local = frameClassicalAcceleration(model(), data, id, ReferenceFrame::LOCAL);
      EXPECT_TRUE((data.oMf[id].R * local.v).isApprox(drift.head<3>(), 1e-12));
    }
  }
}

TEST_F(KinematicsTest, ClassicalAccelerationIsTheSecondDerivativeOfThePosition) {
  Data data(model()), probe(model());
  const ConfigVector q = randomQ(30);
  const Eigen::VectorXd v = randomV(31), a = randomV(32) * 3.0;
  forwardKinematics(model(), data, q, v, a);
  Matrix6X J(6, model().nv);
  const double h = 1e-4;
  for (int id : solo12::footFrameIds(model())) {
    auto position = [&](double t) {
      forwardKinematics(model(), probe, integrate(model(), q, v * t + a * (0.5 * t * t)));
      return Vector3(probe.oMf[id].p);
    };
    const Vector3 numeric = (position(h) - 2.0 * position(0.0) + position(-h)) / (h * h);
    const Motion acc = frameClassicalAcceleration(model(), data, id, ReferenceFrame::LOCAL_WORLD_ALIGNED);
    EXPECT_TRUE(numeric.isApprox(acc.v, 1e-5)) << numeric.transpose() << " vs " << acc.v.transpose();
    // J a + J̇ v
    frameJacobian(model(), data, id, ReferenceFrame::LOCAL_WORLD_ALIGNED, J);
    forwardKinematics(model(), probe, q, v, Eigen::VectorXd::Zero(model().nv));
    const Vector6 drift = frameClassicalAcceleration(model(), probe, id, ReferenceFrame::LOCAL_WORLD_ALIGNED).toVector();
    EXPECT_TRUE((J * a + drift).isApprox(acc.toVector(), 1e-10));
  }
}

TEST_F(KinematicsTest, QueriesBeforeKinematicsAreAnError) {
  Data data(model());
  Matrix6X J(6, model().nv);
  EXPECT_THROW(frameJacobian(model(), data, 0, ReferenceFrame::LOCAL, J), std::logic_error);
  forwardKinematics(model(), data, randomQ(1));
  EXPECT_NO_THROW(frameJacobian(model(), data, 0, ReferenceFrame::LOCAL, J));
  EXPECT_THROW(frameVelocity(model(), data, 0, ReferenceFrame::LOCAL), std::logic_error);
  crba(model(), data, randomQ(2));  // overwrites the placements: frame queries need kinematics again
  EXPECT_THROW(frameJacobian(model(), data, 0, ReferenceFrame::LOCAL, J), std::logic_error);
}

}  // namespace
