#include "wbc/swing.hpp"

#include <gtest/gtest.h>

#include "support/numdiff.hpp"

using wbc::Quintic;
using wbc::SwingTrajectory;

TEST(Quintic, MeetsItsBoundaryConditions) {
  const Quintic q = Quintic::connect(0.1, -0.3, 2.0, 0.25, 0.2);
  EXPECT_NEAR(q.position(0.0), 0.1, 1e-15);
  EXPECT_NEAR(q.velocity(0.0), -0.3, 1e-15);
  EXPECT_NEAR(q.acceleration(0.0), 2.0, 1e-15);
  EXPECT_NEAR(q.position(0.2), 0.25, 1e-12);
  EXPECT_NEAR(q.velocity(0.2), 0.0, 1e-11);
  EXPECT_NEAR(q.acceleration(0.2), 0.0, 1e-9);
  // the derivatives are those of the position
  const double t = 0.07, h = 1e-6;
  EXPECT_NEAR((q.position(t + h) - q.position(t - h)) / (2 * h), q.velocity(t), 1e-8);
  EXPECT_NEAR((q.velocity(t + h) - q.velocity(t - h)) / (2 * h), q.acceleration(t), 1e-7);
}

TEST(SwingTrajectory, LiftsToTheApexAndLandsOnTheTargetAtRest) {
  SwingTrajectory s(0.05, 0.04);
  const double T = 0.24, dt = 0.001;
  s.start(Eigen::Vector3d(0.2, 0.15, 0.0155), T);
  const Eigen::Vector2d target(0.28, 0.14);
  double zmax = 0.0;
  Eigen::Vector3d p = s.position(), v = s.velocity();
  for (int k = 1; k * dt <= T + 1e-12; ++k) {
    s.update(k * dt, target);
    // continuity across the re-planning: the commanded position moves by about v dt each tick
    EXPECT_LT((s.position() - p - dt * v).norm(), 2e-4) << k;
    p = s.position();
    v = s.velocity();
    zmax = std::max(zmax, p.z());
    if (std::abs(k * dt - T / 2) < 1e-9) {
      EXPECT_NEAR(p.z(), 0.0155 + 0.05, 1e-12);  // the apex at mid-swing
    }
  }
  EXPECT_NEAR(zmax, 0.0155 + 0.05, 1e-12);
  EXPECT_TRUE(s.position().head<2>().isApprox(target, 1e-9));
  EXPECT_NEAR(s.position().z(), 0.0155, 1e-12);
  EXPECT_LT(s.velocity().norm(), 1e-6);
  EXPECT_LT(s.acceleration().head<2>().norm(), 1e-3);
}

TEST(SwingTrajectory, AFixedTargetGivesTheLiftOffQuinticAtEveryTick) {
  // re-planning from the state of the current polynomial at each tick must advance the foot: with a fixed
  // target the re-planned quintic is the one from lift-off (half way at mid-swing, by symmetry)
  SwingTrajectory s(0.05, 0.04);
  const double T = 0.24;
  s.start(Eigen::Vector3d(0.0, 0.1, 0.0155), T);
  const Quintic x = Quintic::connect(0.0, 0.0, 0.0, 0.08, T);
  for (int k = 1; k <= 240; ++k) {
    s.update(k * 0.001, Eigen::Vector2d(0.08, 0.1));
    ASSERT_NEAR(s.position().x(), x.position(k * 0.001), 1e-12) << k;
    ASSERT_NEAR(s.velocity().x(), x.velocity(k * 0.001), 1e-10) << k;
    if (k == 120) {
      EXPECT_NEAR(s.position().x(), 0.04, 1e-12);
    }
  }
}

TEST(SwingTrajectory, TheTargetIsFrozenInTheLastFortyMilliseconds) {
  SwingTrajectory s(0.05, 0.04);
  const double T = 0.24;
  s.start(Eigen::Vector3d::Zero(), T);
  for (int k = 1; k <= 200; ++k) s.update(k * 0.001, Eigen::Vector2d(0.1, 0.0));
  const Eigen::Vector3d before = s.position();
  for (int k = 201; k <= 240; ++k) s.update(k * 0.001, Eigen::Vector2d(0.3, 0.2));  // the target jumps: ignored
  EXPECT_NEAR(s.position().x(), 0.1, 1e-9);
  EXPECT_NEAR(s.position().y(), 0.0, 1e-9);
  EXPECT_GT(s.position().x(), before.x() - 1e-12);
  EXPECT_THROW(s.update(0.3, Eigen::Vector2d::Zero()), std::invalid_argument);
  EXPECT_THROW(s.start(Eigen::Vector3d::Zero(), 0.0), std::invalid_argument);
}

TEST(SwingTrajectory, VerticalDerivativesAreThoseOfTheProfile) {
  SwingTrajectory s(0.05, 0.04);
  s.start(Eigen::Vector3d::Zero(), 0.24);
  auto z = [&](double t) {
    SwingTrajectory c(0.05, 0.04);
    c.start(Eigen::Vector3d::Zero(), 0.24);
    c.update(t, Eigen::Vector2d::Zero());
    return c.position().z();
  };
  const double t = 0.07, h = 1e-5;
  s.update(t, Eigen::Vector2d::Zero());
  EXPECT_NEAR((z(t + h) - z(t - h)) / (2 * h), s.velocity().z(), 1e-7 * std::abs(s.velocity().z()));
  EXPECT_NEAR((z(t + h) - 2 * z(t) + z(t - h)) / (h * h), s.acceleration().z(), 1e-4 * (1.0 + std::abs(s.acceleration().z())));
}
