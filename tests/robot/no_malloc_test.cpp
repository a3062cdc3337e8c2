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
    sink += centerOfMass(model, data, q).x();
    sink += jacobianCenterOfMass(model, data, q)(0, 0);
    sink += centroidalCompositeInertia(model, data, q)(0, 0);
    EXPECT_EQ(guard.count(), 0) << "heap allocations inside the algorithms";
  }
  EXPECT_TRUE(std::isfinite(sink));
}
