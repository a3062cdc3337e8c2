// The algorithms run in the 1 kHz loop: none may touch the heap once Data exists.
// Built against robot_nomalloc (the library compiled with EIGEN_RUNTIME_NO_MALLOC).
#include <gtest/gtest.h>

#include <memory>

#include "robot/robot.hpp"
#include "support/allocation_guard.hpp"

using namespace robot;

TEST(NoMalloc, GuardIsArmed) {
  // Eigen must refuse a dynamic allocation inside the scope, or the tests below prove nothing.
  {
    testing_support::NoMallocScope guard;
    EXPECT_DEATH({ Eigen::VectorXd big(100); big.setZero(); }, "heap allocation is forbidden");
  }
  // and any other heap allocation is counted
  long count = 0;
  {
    testing_support::NoMallocScope guard;
    const auto p = std::make_unique<int>(3);
    count = guard.count();
  }
  EXPECT_EQ(count, 1);
}

TEST(NoMalloc, EstimatorAndMotorLawDoNotAllocate) {
  const Model model = solo12::loadModel();
  Estimator estimator(model, EstimatorConfig{});
  SensorData s;
  s.q = solo12::qInit();
  s.accelerometer = Vector3(0, 0, 9.81);
  const std::array<bool, 4> stance{true, false, false, true};
  estimator.reset(s, {true, true, true, true});
  JointCommand cmd = JointCommand::damping(0.1);
  const JointVector limit = JointVector::Constant(2.5);
  double sink = 0.0;
  {
    testing_support::NoMallocScope guard;
    for (int k = 0; k < 10; ++k) sink += estimator.update(s, stance).linearVelocity.x();
    sink += pdTorques(cmd, s.q, s.v, limit)[0];
    checkCommand(cmd);
    EXPECT_EQ(guard.count(), 0);
  }
  EXPECT_TRUE(std::isfinite(sink));
}

TEST(NoMalloc, AlgorithmsDoNotAllocate) {
  const Model model = solo12::loadModel();
  Data data(model);
  const ConfigVector q = randomConfiguration(model, 1);
  const Eigen::VectorXd v = Eigen::VectorXd::Constant(model.nv, 0.3), a = Eigen::VectorXd::Constant(model.nv, -0.2);
  const auto feet = solo12::footFrameIds(model);
  Matrix6X J(6, model.nv);
  double sink = 0.0;
  {
    testing_support::NoMallocScope guard;
    forwardKinematics(model, data, q);
    forwardKinematics(model, data, q, v);
    forwardKinematics(model, data, q, v, a);
    for (int id : feet) {
      for (ReferenceFrame rf : {ReferenceFrame::LOCAL, ReferenceFrame::WORLD, ReferenceFrame::LOCAL_WORLD_ALIGNED}) {
        frameJacobian(model, data, id, rf, J);
        sink += J(0, 6) + frameVelocity(model, data, id, rf).v.x();
      }
      sink += frameClassicalAcceleration(model, data, id, ReferenceFrame::LOCAL_WORLD_ALIGNED).v.x();
    }
    sink += rnea(model, data, q, v, a)[0];
    sink += nonLinearEffects(model, data, q, v)[0];
    sink += gravityTerm(model, data, q)[0];
    sink += crba(model, data, q)(0, 0);
    sink += forwardDynamics(model, data, q, v, a)[0];
    sink += centerOfMass(model, data, q).x();
    sink += jacobianCenterOfMass(model, data, q)(0, 0);
    sink += centroidalCompositeInertia(model, data, q)(0, 0);
    EXPECT_EQ(guard.count(), 0) << "heap allocations inside the algorithms";
  }
  EXPECT_TRUE(std::isfinite(sink));
}
