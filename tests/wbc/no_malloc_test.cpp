// The WBC runs at 1 kHz: its QP and swing trajectories do not allocate. Built against wbc_nomalloc.
#include <gtest/gtest.h>

#include "support/allocation_guard.hpp"
#include "wbc/qp.hpp"
#include "wbc/swing.hpp"

using namespace wbc;

TEST(NoMalloc, TheWbcSizedQpAndTheSwingTrajectoriesDoNotAllocate) {
  // 18 variables, 6 equalities, 24 inequalities: the size of the paper's QP (eq. 6–8)
  std::srand(7);
  const Eigen::MatrixXd L = Eigen::MatrixXd::Random(18, 18);
  const QpMatrix G = L * L.transpose() + Eigen::MatrixXd::Identity(18, 18);
  const QpVector g = QpVector::Random(18) * 3.0;
  const QpConstraints E = QpConstraints::Random(18, 6), C = QpConstraints::Random(18, 24);
  const QpBounds e = QpBounds::Random(6), c = QpBounds::Random(24);
  QpSolver s;
  SwingTrajectory swing;
  swing.start(Eigen::Vector3d::Zero(), 0.24);
  QpStatus status;
  long count = 0;
  {
    testing_support::NoMallocScope guard;
    status = s.solve(G, g, E, e, C, c);
    for (int k = 1; k <= 240; ++k) swing.update(k * 0.001, Eigen::Vector2d(0.05, 0.01));
    count = guard.count();
  }
  EXPECT_EQ(status, QpStatus::Optimal);
  EXPECT_GT(s.iterations(), 6);  // it did add inequalities
  EXPECT_EQ(count, 0);
}
