#include "wbc/qp.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <random>


using namespace wbc;

namespace {

struct Problem {
  QpMatrix G;
  QpVector g;
  QpConstraints E, C;
  QpBounds e, c;
};

Problem randomProblem(int n, int me, int mi, unsigned seed) {
  std::srand(seed);
  Problem p;
  const Eigen::MatrixXd L = Eigen::MatrixXd::Random(n, n);
  p.G = L * L.transpose() + Eigen::MatrixXd::Identity(n, n);
  p.g = QpVector::Random(n) * 3.0;
  p.E = QpConstraints::Random(n, me);
  p.C = QpConstraints::Random(n, mi);
  // feasible by construction: a point meets the equalities and clears every inequality by up to 1
  const QpVector feasible = QpVector::Random(n);
  p.e = p.E.transpose() * feasible;
  p.c = p.C.transpose() * feasible - (QpBounds::Random(mi).array() + 1.0).matrix() * 0.5;
  return p;
}

// The KKT conditions of a solution: stationarity, feasibility, dual feasibility, complementarity.
void expectKkt(const Problem& p, const QpSolver& s, double tol = 1e-8) {
  const QpVector& x = s.x();
  const Eigen::VectorXd stationarity = p.G * x + p.g - p.E * s.equalityMultipliers() - p.C * s.inequalityMultipliers();
  EXPECT_LT(stationarity.norm(), tol * (1.0 + p.g.norm()));
  if (p.E.cols() > 0) {
    EXPECT_LT((p.E.transpose() * x - p.e).cwiseAbs().maxCoeff(), tol);
  }
  if (p.C.cols() > 0) {
    const Eigen::VectorXd slack = p.C.transpose() * x - p.c;
    EXPECT_GT(slack.minCoeff(), -tol);
    EXPECT_GT(s.inequalityMultipliers().minCoeff(), -tol);
    EXPECT_LT(slack.cwiseProduct(s.inequalityMultipliers()).cwiseAbs().maxCoeff(), tol);
  }
}

TEST(Qp, UnconstrainedAndEqualityOnlyProblemsEqualTheirKktSolves) {
  for (unsigned seed = 0; seed < 10; ++seed) {
    const Problem p = randomProblem(12, 5, 0, seed);
    QpSolver s;
    ASSERT_EQ(s.solve(p.G, p.g, p.E, p.e, p.C, p.c), QpStatus::Optimal);
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(17, 17);
    K.topLeftCorner(12, 12) = p.G;
    K.topRightCorner(12, 5) = -p.E;
    K.bottomLeftCorner(5, 12) = p.E.transpose();
    Eigen::VectorXd rhs(17);
    rhs << -p.g, p.e;
    const Eigen::VectorXd sol = K.fullPivLu().solve(rhs);
    EXPECT_TRUE(Eigen::VectorXd(s.x()).isApprox(sol.head(12), 1e-10));
    EXPECT_TRUE(Eigen::VectorXd(s.equalityMultipliers()).isApprox(sol.tail(5), 1e-9));
    Problem free = randomProblem(12, 0, 0, seed);
    ASSERT_EQ(s.solve(free.G, free.g, free.E, free.e, free.C, free.c), QpStatus::Optimal);
    EXPECT_TRUE(Eigen::VectorXd(s.x()).isApprox(Eigen::VectorXd(-free.G.llt().solve(free.g)), 1e-12));
  }
}

TEST(Qp, RandomInequalityProblemsMeetTheKktConditionsAndBeatEveryActiveSet) {
  int activeInequalities = 0;
  for (unsigned seed = 0; seed < 30; ++seed) {
    const int n = 6, mi = 8;
    const Problem p = randomProblem(n, 2, mi, 100 + seed);
    QpSolver s;
    ASSERT_EQ(s.solve(p.G, p.g, p.E, p.e, p.C, p.c), QpStatus::Optimal) << seed;
    expectKkt(p, s);
    activeInequalities += static_cast<int>((s.inequalityMultipliers().array() > 1e-9).count());
    // the optimum of a strictly convex QP: no feasible point of any other active set does better
    const auto cost = [&](const Eigen::VectorXd& x) { return 0.5 * x.dot(p.G * x) + p.g.dot(x); };
    const double best = cost(s.x());
    for (int mask = 0; mask < (1 << mi); ++mask) {
      Eigen::MatrixXd A(n, 2 + __builtin_popcount(mask));
      Eigen::VectorXd b(A.cols());
      A.leftCols(2) = p.E;
      b.head(2) = p.e;
      for (int i = 0, j = 2; i < mi; ++i) {
        if (mask & (1 << i)) A.col(j) = p.C.col(i), b[j++] = p.c[i];
      }
      if (A.cols() > n) continue;
      Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + A.cols(), n + A.cols());
      K.topLeftCorner(n, n) = p.G;
      K.topRightCorner(n, A.cols()) = -A;
      K.bottomLeftCorner(A.cols(), n) = A.transpose();
      Eigen::VectorXd rhs(n + A.cols());
      rhs << -p.g, b;
      Eigen::FullPivLU<Eigen::MatrixXd> lu(K);
      if (lu.rank() < K.rows()) continue;
      const Eigen::VectorXd x = lu.solve(rhs).head(n);
      if ((p.C.transpose() * x - p.c).minCoeff() < -1e-9) continue;  // infeasible for the others
      EXPECT_GE(cost(x), best - 1e-9) << "seed " << seed << " mask " << mask;
    }
  }
  EXPECT_GT(activeInequalities, 30);  // the constraints did bind
}

TEST(Qp, DegenerateConstraintsAreHandled) {
  // x ∈ R², min ½‖x − (2, 2)‖², with the same constraint twice and a parallel, redundant one.
  Problem p;
  p.G = QpMatrix::Identity(2, 2);
  p.g = QpVector::Constant(2, -2.0);
  p.E.resize(2, 0);
  p.e.resize(0);
  p.C.resize(2, 3);
  p.C << -1, -1, -2, -1, -1, -2;  // −x1 − x2 ≥ −1 (twice) and −2(x1 + x2) ≥ −2: all the same half-plane
  p.c.resize(3);
  p.c << -1, -1, -2;
  QpSolver s;
  ASSERT_EQ(s.solve(p.G, p.g, p.E, p.e, p.C, p.c), QpStatus::Optimal);
  EXPECT_TRUE(Eigen::Vector2d(s.x()).isApprox(Eigen::Vector2d(0.5, 0.5), 1e-12));
  expectKkt(p, s);
  // a duplicated equality is consistent: still optimal
  p.E.resize(2, 2);
  p.E << 1, 1, 0, 0;
  p.e.resize(2);
  p.e << 0.25, 0.25;  // x1 = 0.25 twice
  ASSERT_EQ(s.solve(p.G, p.g, p.E, p.e, p.C, p.c), QpStatus::Optimal);
  EXPECT_NEAR(s.x()[0], 0.25, 1e-12);
  EXPECT_NEAR(s.x()[1], 0.75, 1e-12);
}

TEST(Qp, InfeasibleAndNonConvexProblemsAreReported) {
  Problem p;
  p.G = QpMatrix::Identity(1, 1);
  p.g = QpVector::Zero(1);
  p.E.resize(1, 0);
  p.e.resize(0);
  p.C.resize(1, 2);
  p.C << 1, -1;  // x ≥ 1 and −x ≥ 0
  p.c.resize(2);
  p.c << 1, 0;
  QpSolver s;
  EXPECT_EQ(s.solve(p.G, p.g, p.E, p.e, p.C, p.c), QpStatus::Infeasible);
  p.E.resize(1, 2);
  p.E << 1, 1;
  p.e.resize(2);
  p.e << 0, 1;  // x = 0 and x = 1
  p.C.resize(1, 0);
  p.c.resize(0);
  EXPECT_EQ(s.solve(p.G, p.g, p.E, p.e, p.C, p.c), QpStatus::Infeasible);
  p.G(0, 0) = -1.0;
  EXPECT_EQ(s.solve(p.G, p.g, p.E, p.e, p.C, p.c), QpStatus::NotConvex);
}

}  // namespace
