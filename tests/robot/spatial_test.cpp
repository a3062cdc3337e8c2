#include "robot/spatial.hpp"

#include <gtest/gtest.h>

#include "support/numdiff.hpp"

using namespace robot;
using testing_support::centralJacobian;

namespace {

SE3 randomSE3(unsigned seed) {
  std::srand(seed);
  return exp6(Vector6::Random() * 2.0);
}

TEST(Spatial, ExpLogRoundTrip) {
  for (unsigned s = 0; s < 20; ++s) {
    std::srand(s);
    const Vector6 xi = Vector6::Random() * (s < 10 ? 1.5 : 1e-6);
    EXPECT_TRUE(log6(exp6(xi)).isApprox(xi, 1e-10)) << xi.transpose();
    const Vector3 phi = xi.tail<3>();
    EXPECT_TRUE(log3(exp3(phi)).isApprox(phi, 1e-10));
    EXPECT_TRUE(exp3(phi).transpose().isApprox(exp3(-phi), 1e-12));
  }
  // near π the logarithm still returns |φ| ≤ π
  const Vector3 phi = Vector3(1, 2, 3).normalized() * (M_PI - 1e-9);
  EXPECT_NEAR(log3(exp3(phi)).norm(), M_PI - 1e-9, 1e-7);
}

TEST(Spatial, Exp6MatchesConstantTwistMotion) {
  // Integrating a constant body twist with many small steps must reproduce exp6.
  const Vector6 xi = (Vector6() << 0.3, -0.2, 0.5, 0.7, -0.4, 1.1).finished();
  SE3 M;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const Vector3 dv = xi.head<3>() / n, dw = xi.tail<3>() / n;
    M = M * SE3(exp3(dw), dv);
  }
  const SE3 E = exp6(xi);
  EXPECT_TRUE(M.R.isApprox(E.R, 1e-6));
  EXPECT_TRUE(M.p.isApprox(E.p, 1e-4));
}

TEST(Spatial, JacobiansOfExpAndLogMatchFiniteDifferences) {
  for (unsigned s = 0; s < 10; ++s) {
    std::srand(100 + s);
    const Vector6 xi = Vector6::Random() * (s < 5 ? 1.2 : 1e-5);
    // exp6(ξ + δ) = exp6(ξ) exp6(Jexp6 δ)
    const Eigen::MatrixXd Jnum = centralJacobian(
        [&](int k, double h) {
          Vector6 d = Vector6::Zero();
          d[k] = h;
          return Eigen::VectorXd(log6(exp6(xi).inverse() * exp6(xi + d)));
        },
        6);
    EXPECT_TRUE(Jnum.isApprox(Jexp6(xi), 1e-8)) << "xi = " << xi.transpose() << "\n" << Jnum << "\n\n" << Jexp6(xi);
    const SE3 M = exp6(xi);
    const Eigen::MatrixXd Jlog = centralJacobian(
        [&](int k, double h) {
          Vector6 d = Vector6::Zero();
          d[k] = h;
          return Eigen::VectorXd(log6(M * exp6(d)));
        },
        6);
    EXPECT_TRUE(Jlog.isApprox(Jlog6(M), 1e-7));
    EXPECT_TRUE((Jlog6(M) * Jexp6(log6(M))).isApprox(Matrix6::Identity(), 1e-10));
    const Vector3 phi = xi.tail<3>();
    const Eigen::MatrixXd J3 = centralJacobian(
        [&](int k, double h) {
          Vector3 d = Vector3::Zero();
          d[k] = h;
          return Eigen::VectorXd(log3(exp3(phi).transpose() * exp3(phi + d)));
        },
        3);
    EXPECT_TRUE(J3.isApprox(Jexp3(phi), 1e-8));
    EXPECT_TRUE((Jlog3(phi) * Jexp3(phi)).isApprox(Matrix3::Identity(), 1e-10));
  }
}

TEST(Spatial, ActionsAgreeWithTheirMatrices) {
  const SE3 M = randomSE3(3);
  std::srand(4);
  const Motion m(Vector6::Random());
  const Force f(Vector6::Random());
  const Matrix6 X = M.toActionMatrix();
  EXPECT_TRUE(M.act(m).toVector().isApprox(X * m.toVector(), 1e-12));
  EXPECT_TRUE(M.actInv(M.act(m)).toVector().isApprox(m.toVector(), 1e-12));
  // forces transform with X^{-T}
  EXPECT_TRUE(M.act(f).toVector().isApprox(X.inverse().transpose() * f.toVector(), 1e-10));
  EXPECT_TRUE(M.actInv(M.act(f)).toVector().isApprox(f.toVector(), 1e-12));
  // power is frame independent
  EXPECT_NEAR(M.act(f).dot(M.act(m)), f.dot(m), 1e-12);
  // (M N)⁻¹ = N⁻¹ M⁻¹
  const SE3 N = randomSE3(5);
  const SE3 a = (M * N).inverse(), b = N.inverse() * M.inverse();
  EXPECT_TRUE(a.R.isApprox(b.R, 1e-12) && a.p.isApprox(b.p, 1e-12));
}

TEST(Spatial, InertiaTransformMatchesTheSixBySixFormula) {
  const Matrix3 Ic = (Matrix3() << 0.3, 0.01, -0.02, 0.01, 0.2, 0.03, -0.02, 0.03, 0.4).finished();
  const Inertia I = Inertia::FromCom(1.7, Vector3(0.1, -0.2, 0.3), Ic);
  EXPECT_TRUE(I.com().isApprox(Vector3(0.1, -0.2, 0.3), 1e-14));
  EXPECT_TRUE(I.inertiaAboutCom().isApprox(Ic, 1e-14));
  const SE3 M = randomSE3(7);
  const Matrix6 X = M.toActionMatrix();
  const Matrix6 expected = X.inverse().transpose() * I.matrix() * X.inverse();  // I_A = X* I_B X⁻¹
  EXPECT_TRUE(I.transformedBy(M).matrix().isApprox(expected, 1e-10));
  std::srand(8);
  const Motion m(Vector6::Random());
  EXPECT_TRUE((I * m).toVector().isApprox(I.matrix() * m.toVector(), 1e-12));
}

TEST(Spatial, CrossProductsAreTheDerivativeOfTheAction) {
  // d/dt (exp(t m) acting on n) at t = 0 is -m × n for the inverse action: check m × n = ad_m n.
  std::srand(11);
  const Motion m(Vector6::Random()), n(Vector6::Random());
  const Force f(Vector6::Random());
  const double h = 1e-6;
  const Vector6 num = (exp6(m.toVector() * h).act(n).toVector() - exp6(-m.toVector() * h).act(n).toVector()) / (2 * h);
  EXPECT_TRUE(num.isApprox(m.cross(n).toVector(), 1e-8));
  // duality: (m × n)·f = -n·(m ×* f)
  EXPECT_NEAR(f.dot(m.cross(n)), -m.crossDual(f).dot(n), 1e-12);
}

}  // namespace
