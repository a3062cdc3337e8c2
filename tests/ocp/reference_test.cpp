#include "ocp/reference.hpp"

#include <gtest/gtest.h>

#include "support/ocp_fixture.hpp"

using namespace ocp;

TEST(VelocityProfile, CubicBetweenKnotsWithZeroSlopeAtThem) {
  const VelocityProfile forward = VelocityProfile::named("forward");
  EXPECT_DOUBLE_EQ(forward.at(0.5).vx, 0.0);
  EXPECT_DOUBLE_EQ(forward.at(2.0).vx, 0.25);
  EXPECT_DOUBLE_EQ(forward.at(5.0).vx, 0.8);
  EXPECT_NEAR(forward.at(3.5).vx, 0.65, 1e-12);  // the midpoint of 0.5 → 0.8
  const double h = 1e-6;
  EXPECT_NEAR((forward.at(4.0 + h).vx - forward.at(4.0 - h).vx) / (2 * h), 0.0, 1e-5);
  EXPECT_DOUBLE_EQ(forward.duration(), 10.0);
  const VelocityProfile s = VelocityProfile::named("s-curve");
  EXPECT_DOUBLE_EQ(s.at(1.0).wz, 0.8);
  EXPECT_DOUBLE_EQ(s.at(3.0).wz, -0.8);
  EXPECT_DOUBLE_EQ(s.duration(), 12.0);
  EXPECT_THROW(VelocityProfile::named("sprint"), std::invalid_argument);
  EXPECT_THROW(VelocityProfile({{1.0, 0, 0, 0}, {1.0, 0, 0, 0}}), std::invalid_argument);
}

TEST(Reference, ArcIntegrationOfAConstantTwist) {
  // a full circle comes back to the start
  const Twist2d turn{0.5, 0.0, 1.0};
  const Eigen::Vector3d full = integrateTwist(turn, 2 * M_PI);
  EXPECT_NEAR(full.head<2>().norm(), 0.0, 1e-12);
  const Eigen::Vector3d quarter = integrateTwist(turn, M_PI / 2);  // radius 0.5, turning left
  EXPECT_NEAR(quarter.x(), 0.5, 1e-12);
  EXPECT_NEAR(quarter.y(), 0.5, 1e-12);
  EXPECT_TRUE(integrateTwist({0.3, -0.2, 0.0}, 2.0).isApprox(Eigen::Vector3d(0.6, -0.4, 0.0)));
  std::vector<Vector12> x;
  planReference(Vector3(1, 2, 0), M_PI / 2, {0.4, 0.0, 0.5}, 0.21, 0.02, 24, x);
  ASSERT_EQ(x.size(), 25u);
  EXPECT_NEAR(x[24][5], M_PI / 2 + 0.5 * 0.48, 1e-12);
  EXPECT_NEAR(x[0][6], 0.0, 1e-12);  // heading +y: forward speed along y
  EXPECT_NEAR(x[0][7], 0.4, 1e-12);
  EXPECT_DOUBLE_EQ(x[10][2], 0.21);
  EXPECT_DOUBLE_EQ(x[10][11], 0.5);
}

TEST(FootstepHeuristic, FeetLandUnderTheShouldersAtRestAndAheadWhenMoving) {
  const OcpConfig config;
  GaitSchedule gait(GaitType::Trot);
  const double h = soloComHeight();
  for (double vx : {0.0, 0.5}) {
    std::vector<Vector12> xref;
    planReference(Vector3(0, 0, h), 0.0, {vx, 0.0, 0.0}, h, config.dt, 24, xref);
    std::vector<FootVectors> r;
    const FootVectors feet = feetUnderShoulders(0, 0, 0, config.footholdHeight);
    planFootholds(config, soloConstants(), gait, xref, feet, Vector3(vx, 0, 0), {vx, 0, 0}, h, r);
    // FL is in stance at node 0: it stays where it stands
    EXPECT_TRUE(r[0][0].isApprox(feet[0]));
    EXPECT_TRUE(r[11][0].isApprox(feet[0]));
    // FR touches down at node 12: the shoulder at that node plus (T/2) v (T = 0.24 s)
    const Vector3 shoulder = xref[12].head<3>() + soloConstants().shoulders[1];
    EXPECT_NEAR(r[12][1].x(), shoulder.x() + 0.12 * vx, 1e-12) << vx;
    EXPECT_NEAR(r[12][1].y(), shoulder.y(), 1e-12);
    EXPECT_DOUBLE_EQ(r[12][1].z(), config.footholdHeight);
    EXPECT_TRUE(r[5][1].isApprox(r[12][1]));  // swing nodes show the coming foothold
  }
  // every term of eq. 11 when the robot is off its reference and turning: the measured velocity v
  // and the reference v* differ, ω* ≠ 0. At FR's touchdown (node 12) the reference has turned by
  // ω* t_12 and both velocities are turned with it.
  {
    const Twist2d vref{0.5, 0.0, 0.4};
    const Vector3 vMeasured(0.3, 0.1, 0.0);
    std::vector<Vector12> xt;
    planReference(Vector3(0, 0, h), 0.0, vref, h, config.dt, 24, xt);
    std::vector<FootVectors> r;
    planFootholds(config, soloConstants(), gait, xt, feetUnderShoulders(0, 0, 0, 0.0155), vMeasured, vref, h, r);
    const double yaw = xt[12][5];
    const Eigen::Rotation2Dd turn(yaw);
    const Eigen::Vector2d v = turn * vMeasured.head<2>(), vr(xt[12][6], xt[12][7]);
    const Eigen::Vector2d cross(v.y() * vref.wz, -v.x() * vref.wz);  // (v × ω* ẑ), horizontal
    const Eigen::Vector2d shoulder = xt[12].head<2>() + turn * soloConstants().shoulders[1].head<2>();
    const Eigen::Vector2d expected =
        shoulder + 0.12 * v + config.heuristicGain * (v - vr) + 0.5 * std::sqrt(h / soloConstants().gravity) * cross;
    EXPECT_LT((r[12][1].head<2>() - expected).norm(), 1e-12);
    // each of the two terms moves the foothold by millimetres: dropping either breaks the line above
    EXPECT_GT((config.heuristicGain * (v - vr)).norm(), 5e-3);
    EXPECT_GT((0.5 * std::sqrt(h / soloConstants().gravity) * cross).norm(), 5e-3);
  }
  // the feedback term and the clamp
  std::vector<Vector12> xref;
  planReference(Vector3(0, 0, h), 0.0, {0.0, 0.0, 0.0}, h, config.dt, 24, xref);
  std::vector<FootVectors> r;
  planFootholds(config, soloConstants(), gait, xref, feetUnderShoulders(0, 0, 0, 0.0155), Vector3(5.0, 0, 0), {}, h, r);
  EXPECT_NEAR(r[12][1].x() - (xref[12][0] + soloConstants().shoulders[1].x()), config.heuristicClamp, 1e-12);
}
