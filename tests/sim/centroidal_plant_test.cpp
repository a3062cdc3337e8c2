#include "sim/centroidal_plant.hpp"

#include <gtest/gtest.h>

#include "robot/robot.hpp"

using robot::Matrix3;
using robot::Vector3;
using sim::CentroidalPlant;

namespace {

// The Solo-12's own numbers at q_init.
struct SoloInertia {
  double mass;
  Matrix3 I;
  SoloInertia() {
    const robot::Model model = robot::solo12::loadModel();
    robot::Data data(model);
    const robot::ConfigVector q = robot::configuration(model, Vector3::Zero(), Matrix3::Identity(), robot::solo12::qInit());
    I = robot::centroidalCompositeInertia(model, data, q);
    mass = model.mass;
  }
};
const SoloInertia& solo() {
  static const SoloInertia s;
  return s;
}
const CentroidalPlant::Forces kZero{};

TEST(CentroidalPlant, MomentumIsConservedWithoutForces) {
  CentroidalPlant plant(solo().mass, solo().I, Vector3::Zero());
  CentroidalPlant::State s;
  s.v = Vector3(0.3, -0.1, 0.2);
  s.w = Vector3(1.0, -2.0, 3.0);  // a tumbling motion: the gyroscopic term matters
  plant.reset(s);
  const Vector3 L0 = plant.angularMomentum(), P0 = plant.linearMomentum();
  const double E0 = 0.5 * s.w.dot(L0);
  for (int k = 0; k < 100; ++k) plant.step(0.02, kZero, kZero);
  const Vector3 L = plant.angularMomentum();
  EXPECT_TRUE(L.isApprox(L0, 1e-7)) << L.transpose() << " vs " << L0.transpose();
  EXPECT_TRUE(plant.linearMomentum().isApprox(P0, 1e-12));
  EXPECT_NEAR(0.5 * plant.state().w.dot(L), E0, 1e-7 * E0);
  EXPECT_NEAR(plant.time(), 2.0, 1e-12);
  // the angular velocity itself does change (I_W rotates): the test is not trivially passing
  EXPECT_GT((plant.state().w - s.w).norm(), 0.1);
}

TEST(CentroidalPlant, BallisticCentreOfMassUnderGravityAlone) {
  const Vector3 g(0.0, 0.0, -9.81);
  CentroidalPlant plant(solo().mass, solo().I, g);
  CentroidalPlant::State s;
  s.p = Vector3(0.1, 0.2, 0.3);
  s.v = Vector3(0.5, 0.0, 2.0);
  plant.reset(s);
  for (int k = 0; k < 50; ++k) plant.step(0.02, kZero, kZero);
  const double t = 1.0;
  // 50 re-initialised intervals at rtol 1e-8: an accumulated error of order 50 × 1e-8
  EXPECT_TRUE(plant.state().p.isApprox(s.p + s.v * t + 0.5 * g * t * t, 1e-6))
      << (plant.state().p - (s.p + s.v * t + 0.5 * g * t * t)).transpose();
  EXPECT_TRUE(plant.state().v.isApprox(s.v + g * t, 1e-9));
}

TEST(CentroidalPlant, FeetCarryingTheWeightHoldItStillAndAnOffsetForceTurnsIt) {
  const Vector3 g(0.0, 0.0, -9.81);
  CentroidalPlant plant(solo().mass, solo().I, g);
  CentroidalPlant::Forces f{}, r{};
  const double w = solo().mass * 9.81 / 4.0;
  const double x[] = {0.19, 0.19, -0.19, -0.19}, y[] = {0.15, -0.15, 0.15, -0.15};
  for (int i = 0; i < 4; ++i) f[i] = Vector3(0, 0, w), r[i] = Vector3(x[i], y[i], -0.22);
  plant.reset({});
  for (int k = 0; k < 50; ++k) plant.step(0.02, f, r);
  EXPECT_LT(plant.state().p.norm() + plant.state().v.norm() + plant.state().w.norm(), 1e-10);
  // an extra vertical force at the front feet pitches the body nose-up (negative pitch rate about y)
  for (int i = 0; i < 2; ++i) f[i].z() += 1.0;
  plant.reset({});
  plant.step(0.02, f, r);
  EXPECT_LT(plant.state().w.y(), 0.0);
  EXPECT_GT(plant.state().v.z(), 0.0);
}

TEST(CentroidalPlant, BadInputsAreRefused) {
  EXPECT_THROW(CentroidalPlant(-1.0, Matrix3::Identity(), Vector3::Zero()), std::invalid_argument);
  CentroidalPlant plant(1.0, Matrix3::Identity(), Vector3::Zero());
  CentroidalPlant::Forces f{};
  f[2].x() = std::nan("");
  EXPECT_THROW(plant.step(0.02, f, kZero), std::invalid_argument);
  EXPECT_THROW(plant.step(0.0, kZero, kZero), std::invalid_argument);
}

}  // namespace
