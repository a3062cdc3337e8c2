#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "robot/robot.hpp"
#include "support/numdiff.hpp"
#include "support/solo_fixture.hpp"

using namespace robot;

namespace {

using CentroidalTest = SoloTest;

TEST_F(CentroidalTest, CentreOfMassIsTheMassWeightedMeanOfTheBodies) {
  Data data(model());
  const ConfigVector q = randomQ(1);
  forwardKinematics(model(), data, q);
  Vector3 sum = Vector3::Zero();
  for (int i = 0; i < model().nbodies(); ++i) {
    sum += model().bodies[i].inertia.m * data.oMi[i].act(model().bodies[i].inertia.com());
  }
  const Vector3 com = centerOfMass(model(), data, q);
  EXPECT_TRUE(com.isApprox(sum / model().mass, 1e-14));
  jacobianCenterOfMass(model(), data, q);
  EXPECT_TRUE(data.com.isApprox(com, 1e-14));
  centroidalCompositeInertia(model(), data, q);
  EXPECT_TRUE(data.com.isApprox(com, 1e-14));
}

TEST_F(CentroidalTest, CentreOfMassLiesOnTheSagittalPlaneBySymmetry) {
  Data data(model());
  const ConfigVector q0 = configuration(model(), Vector3::Zero(), Matrix3::Identity(), Eigen::VectorXd::Zero(12));
  EXPECT_NEAR(centerOfMass(model(), data, q0).y(), 0.0, 1e-12);
  const ConfigVector qi = configuration(model(), Vector3::Zero(), Matrix3::Identity(), solo12::qInit());
  const Vector3 c = centerOfMass(model(), data, qi);
  EXPECT_NEAR(c.y(), 0.0, 1e-12);
  EXPECT_NEAR(c.x(), -0.018, 5e-4);  // the spec's "CoM about (-0.018, 0, -0.022) from the base origin"
  EXPECT_NEAR(c.z(), -0.022, 5e-4);
}

TEST_F(CentroidalTest, ComJacobianMatchesFiniteDifferences) {
  Data data(model()), probe(model());
  for (unsigned seed = 0; seed < 5; ++seed) {
    const ConfigVector q = randomQ(seed);
    const Matrix3X J = jacobianCenterOfMass(model(), data, q);
    const Eigen::MatrixXd num = testing_support::centralJacobian(
        [&](int k, double h) {
          return Eigen::VectorXd(centerOfMass(model(), probe, integrate(model(), q, Eigen::VectorXd::Unit(18, k) * h)));
        },
        18);
    EXPECT_TRUE(num.isApprox(J, 1e-8)) << num << "\n\n" << J;
    // and against the mass matrix: linear momentum m ċ = R M[0:3, :] v
    const Eigen::MatrixXd M = crba(model(), data, q);
    EXPECT_TRUE((basePlacement(q).R * M.topRows<3>() / model().mass).isApprox(J, 1e-12));
  }
}

TEST_F(CentroidalTest, CompositeInertiaGivesTheAngularMomentumOfARigidRotation) {
  Data data(model());
  for (unsigned seed = 0; seed < 5; ++seed) {
    const ConfigVector q = randomQ(seed);
    const Matrix3 I = centroidalCompositeInertia(model(), data, q);
    const Vector3 com = data.com;
    EXPECT_TRUE(I.isApprox(I.transpose(), 1e-14));
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Matrix3>(I).eigenvalues().minCoeff(), 0.0);
    // frozen joints, base spinning at ω: the spatial momentum from the mass matrix (base frame, about
    // the base origin) moved to the CoM must be I ω.
    Eigen::VectorXd v = Eigen::VectorXd::Zero(18);
    std::srand(seed);
    v.segment<3>(3) = Vector3::Random();
    const Eigen::MatrixXd M = crba(model(), data, q);
    const Vector6 h = M.topRows<6>() * v;
    const SE3 base = basePlacement(q);
    const Vector3 cInBase = base.actInv(com);
    const Vector3 angularAboutCom = base.R * (h.tail<3>() - cInBase.cross(h.head<3>()));
    EXPECT_TRUE(angularAboutCom.isApprox(I * (base.R * v.segment<3>(3)), 1e-12));
  }
}

TEST_F(CentroidalTest, CompositeInertiaIsInvariantToTheBasePoseUpToRotation) {
  Data data(model());
  const ConfigVector q1 = configuration(model(), Vector3::Zero(), Matrix3::Identity(), solo12::qInit());
  const Matrix3 R = exp3(Vector3(0.1, -0.2, 0.7));
  const ConfigVector q2 = configuration(model(), Vector3(1, 2, 3), R, solo12::qInit());
  const Matrix3 I1 = centroidalCompositeInertia(model(), data, q1);
  const Matrix3 I2 = centroidalCompositeInertia(model(), data, q2);
  EXPECT_TRUE(I2.isApprox(R * I1 * R.transpose(), 1e-12));
}

}  // namespace
