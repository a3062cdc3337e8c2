#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "robot/robot.hpp"
#include "support/numdiff.hpp"
#include "support/solo_fixture.hpp"

using namespace robot;

namespace {

using DynamicsTest = SoloTest;

TEST_F(DynamicsTest, MassMatrixIsSymmetricPositiveDefinite) {
  Data data(model());
  for (unsigned seed = 0; seed < 10; ++seed) {
    const Eigen::MatrixXd M = crba(model(), data, randomQ(seed));
    EXPECT_TRUE(M.isApprox(M.transpose(), 1e-15));
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(M);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
    EXPECT_TRUE((M.topLeftCorner<3, 3>().isApprox(model().mass * Matrix3::Identity(), 1e-14)));
  }
}

TEST_F(DynamicsTest, RneaIsAffineInTheAccelerationWithSlopeM) {
  Data data(model());
  for (unsigned seed = 0; seed < 10; ++seed) {
    const ConfigVector q = randomQ(seed);
    const Eigen::VectorXd v = randomV(seed + 100), a = randomV(seed + 200);
    const Eigen::VectorXd tauA = rnea(model(), data, q, v, a);
    const Eigen::VectorXd tau0 = rnea(model(), data, q, v, Eigen::VectorXd::Zero(model().nv));
    const Eigen::MatrixXd M = crba(model(), data, q);
    EXPECT_TRUE((tauA - tau0).isApprox(M * a, 1e-12)) << (tauA - tau0 - M * a).transpose();
    EXPECT_TRUE(nonLinearEffects(model(), data, q, v).isApprox(tau0, 1e-14));
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model().nv);
    EXPECT_TRUE(gravityTerm(model(), data, q).isApprox(rnea(model(), data, q, zero, zero), 1e-14));
  }
}

TEST_F(DynamicsTest, GravityTermIsTheGradientOfThePotentialEnergy) {
  Data data(model()), probe(model());
  const ConfigVector q = randomQ(7);
  const Eigen::VectorXd g = gravityTerm(model(), data, q);
  // U(q) = -m g·com(q); g(q) = dU/dq in the local tangent coordinates.
  const Eigen::MatrixXd dU = testing_support::centralJacobian(
      [&](int k, double h) {
        const Vector3 c = centerOfMass(model(), probe, integrate(model(), q, Eigen::VectorXd::Unit(18, k) * h));
        return Eigen::VectorXd::Constant(1, -model().mass * model().gravity.dot(c));
      },
      18);
  EXPECT_TRUE(dU.transpose().isApprox(g, 1e-8)) << dU << "\n" << g.transpose();
  // the base carries the whole weight: g's base force is m·|g| up, in the base frame
  EXPECT_TRUE(g.head<3>().isApprox(basePlacement(q).R.transpose() * Vector3(0, 0, model().mass * 9.81), 1e-12));
}

TEST_F(DynamicsTest, PowerBalanceAlongTheForwardDynamics) {
  // Along q̈ = M⁻¹(τ − b): dT/dt = vᵀ(τ − g), T = ½ vᵀ M v.
  Data data(model());
  for (unsigned seed = 0; seed < 5; ++seed) {
    const ConfigVector q = randomQ(seed);
    const Eigen::VectorXd v = randomV(seed + 10), tau = randomV(seed + 20);
    const Eigen::VectorXd a = forwardDynamics(model(), data, q, v, tau);
    EXPECT_TRUE(rnea(model(), data, q, v, a).isApprox(tau, 1e-10));  // forward and inverse dynamics agree
    const Eigen::VectorXd g = gravityTerm(model(), data, q);
    auto kinetic = [&](double t) {
      const Eigen::VectorXd vt = v + t * a;
      const Eigen::MatrixXd Mt = crba(model(), data, integrate(model(), q, v * t + a * (0.5 * t * t)));
      return 0.5 * vt.dot(Mt * vt);
    };
    // Richardson extrapolation of two central differences: error O(h⁴), the accelerations of the light
    // legs under random torques being large.
    const double dTdt = testing_support::richardsonDerivative(kinetic, 1e-4);
    const double power = v.dot(tau - g);
    EXPECT_NEAR(dTdt, power, 1e-7 * (1.0 + std::abs(power))) << "seed " << seed;
  }
}

TEST_F(DynamicsTest, BaseWrenchIsTheRateOfChangeOfTheTotalMomentum) {
  // Newton–Euler for the whole robot: d/dt h_world = base wrench + gravity wrench (world origin).
  // Catches what the power balance cannot (e.g. an error in the power-free gyroscopic terms).
  Data data(model());
  for (unsigned seed = 0; seed < 5; ++seed) {
    const ConfigVector q = randomQ(seed);
    const Eigen::VectorXd v = randomV(seed + 30), a = randomV(seed + 40);
    const Eigen::VectorXd tau = rnea(model(), data, q, v, a);
    const Force baseWrench = basePlacement(q).act(Force(Vector6(tau.head<6>())));
    const Vector3 com = centerOfMass(model(), data, q);
    const Force gravity(model().mass * model().gravity, com.cross(model().mass * model().gravity));
    auto momentum = [&](double t) {
      const ConfigVector qt = integrate(model(), q, v * t + a * (0.5 * t * t));
      const Vector6 hBase = crba(model(), data, qt).topRows<6>() * (v + t * a);
      return basePlacement(qt).act(Force(hBase)).toVector();
    };
    const Vector6 rate = testing_support::richardsonDerivative(momentum, 1e-4);
    EXPECT_TRUE(rate.isApprox((baseWrench + gravity).toVector(), 1e-7)) << rate.transpose() << "\n"
                                                                        << (baseWrench + gravity).toVector().transpose();
  }
}

TEST_F(DynamicsTest, MassMatrixColumnsAreRneaResponses) {
  Data data(model());
  const ConfigVector q = randomQ(3);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model().nv);
  const Eigen::MatrixXd M = crba(model(), data, q);
  const Eigen::VectorXd g = gravityTerm(model(), data, q);
  for (int k = 0; k < model().nv; ++k) {
    const Eigen::VectorXd col = rnea(model(), data, q, zero, Eigen::VectorXd::Unit(model().nv, k)) - g;
    EXPECT_TRUE(col.isApprox(M.col(k), 1e-12)) << "column " << k;
  }
}

TEST_F(DynamicsTest, LegsAreDecoupledInTheMassMatrix) {
  Data data(model());
  const Eigen::MatrixXd M = crba(model(), data, randomQ(4));
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      if (i != j) {
        EXPECT_EQ((M.block<3, 3>(6 + 3 * i, 6 + 3 * j).norm()), 0.0);
      }
    }
  }
}

}  // namespace
