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
  // ω* t_12 and both velocities are turned with it. In the walk gait FL's swing (6 nodes) and stance
  // (18) differ, which tells T_swing (paper) from T_stance (code); the cross term is √(h/g) as printed
  // and ½ √(h/g) in the code form.
  for (const char* form : {"paper", "code"}) {
    OcpConfig c;
    c.heuristic = robot::config::fromName<Heuristic>(form, "heuristic");
    const bool paper = c.heuristic == Heuristic::Paper;
    const double crossGain = (paper ? 1.0 : 0.5) * std::sqrt(h / soloConstants().gravity);
    const Twist2d vref{0.5, 0.0, 0.4};
    const Vector3 vMeasured(0.3, 0.1, 0.0);
    std::vector<Vector12> xt;
    planReference(Vector3(0, 0, h), 0.0, vref, h, c.dt, 24, xt);
    auto expectedAt = [&](int k, int foot, double T) {
      const double yaw = xt[k][5];
      const Eigen::Rotation2Dd turn(yaw);
      const Eigen::Vector2d v = turn * vMeasured.head<2>(), vr(xt[k][6], xt[k][7]);
      const Eigen::Vector2d cross(v.y() * vref.wz, -v.x() * vref.wz);  // (v × ω* ẑ), horizontal
      const Eigen::Vector2d shoulder = xt[k].head<2>() + turn * soloConstants().shoulders[foot].head<2>();
      // each of the two last terms moves the foothold by millimetres: dropping either breaks the check
      EXPECT_GT((c.heuristicGain * (v - vr)).norm(), 5e-3);
      EXPECT_GT((crossGain * cross).norm(), 5e-3);
      return Eigen::Vector2d(shoulder + 0.5 * T * v + c.heuristicGain * (v - vr) + crossGain * cross);
    };
    std::vector<FootVectors> r;
    planFootholds(c, soloConstants(), gait, xt, feetUnderShoulders(0, 0, 0, 0.0155), vMeasured, vref, h, r);
    EXPECT_LT((r[12][1].head<2>() - expectedAt(12, 1, 0.24)).norm(), 1e-12) << form;
    GaitSchedule walk(GaitType::Walk);
    planFootholds(c, soloConstants(), walk, xt, feetUnderShoulders(0, 0, 0, 0.0155), vMeasured, vref, h, r);
    EXPECT_LT((r[6][0].head<2>() - expectedAt(6, 0, paper ? 0.12 : 0.36)).norm(), 1e-12) << form;
  }
  // the feedback term and the clamp
  std::vector<Vector12> xref;
  planReference(Vector3(0, 0, h), 0.0, {0.0, 0.0, 0.0}, h, config.dt, 24, xref);
  std::vector<FootVectors> r;
  planFootholds(config, soloConstants(), gait, xref, feetUnderShoulders(0, 0, 0, 0.0155), Vector3(5.0, 0, 0), {}, h, r);
  EXPECT_NEAR(r[12][1].x() - (xref[12][0] + soloConstants().shoulders[1].x()), config.heuristicClamp, 1e-12);
}

TEST(FootstepHeuristic, TheMpcTakesEquationElevensHeightFromTheMeasuredState) {
  // paper: h the measured height (x0's CoM height), code: the reference height; the difference in
  // footholds is the cross term's √h alone
  const Twist2d vref{0.5, 0.0, 0.6};
  MpcInput in;
  in.height = soloComHeight();
  in.x0[2] = in.height + 0.04;
  in.x0[6] = 0.4;
  in.velocity = Vector3(0.4, 0.05, 0.0);
  in.reference = vref;
  in.feet = feetUnderShoulders(0, 0, 0, 0.0155);
  GaitSchedule gait(GaitType::Trot);
  auto foothold = [&](const char* form, double height) {
    OcpConfig c;
    c.heuristic = robot::config::fromName<Heuristic>(form, "heuristic");
    const CentroidalFormulation f(c, soloConstants(), Variant::Nonlinear);
    Horizon h;
    in.x0[2] = height;
    planHorizon(f, in, gait, h);
    return Eigen::Vector2d(h.footholds[12][1].head<2>());
  };
  // the paper form follows the measured height, the code form does not
  EXPECT_GT((foothold("paper", in.height + 0.04) - foothold("paper", in.height)).norm(), 1e-4);
  EXPECT_EQ((foothold("code", in.height + 0.04) - foothold("code", in.height)).norm(), 0.0);
}
