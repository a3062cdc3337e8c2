#include "wbc/whole_body.hpp"

#include <gtest/gtest.h>

#include <Eigen/SVD>

#include "support/solo_fixture.hpp"

using namespace wbc;
using robot::ReferenceFrame;

namespace {

/// A walking-like state: standing posture, base tilted a little, random velocities, FL + HR in stance.
struct WalkingState {
  robot::ConfigVector q;
  robot::TangentVector v;
  WbcInput in;
};

WalkingState walkingState(const robot::Model& model, unsigned seed, const Contacts& contacts = {true, false, false, true}) {
  WalkingState s;
  std::srand(seed);
  const Eigen::VectorXd qj = robot::solo12::qInit() + 0.1 * Eigen::VectorXd::Random(12);
  const robot::Matrix3 R = robot::exp3(Eigen::Vector3d(0.05, -0.04, 0.8) + 0.02 * Eigen::Vector3d::Random());
  s.q = robot::configuration(model, Eigen::Vector3d(0.1, -0.2, 0.23), R, qj);
  s.v = 0.3 * Eigen::VectorXd::Random(18);
  s.in.contacts = contacts;
  robot::Data data(model);
  robot::forwardKinematics(model, data, s.q);
  const auto feet = robot::solo12::footFrameIds(model);
  int nc = 0;
  for (bool c : contacts) nc += c;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d p = data.oMf[feet[i]].p;
    s.in.forces[i] = contacts[i] ? Eigen::Vector3d(0.8, -0.5, 24.5 / nc) : Eigen::Vector3d::Zero();
    s.in.feetPosition[i] = p + Eigen::Vector3d(0.01, -0.005, 0.008);
    s.in.feetVelocity[i] = Eigen::Vector3d(0.4, 0.1, -0.2);
    s.in.feetAcceleration[i] = Eigen::Vector3d(2.0, -1.0, 3.0);
  }
  s.in.reference = {0.4, 0.1, 0.3};
  return s;
}

/// The right-hand side of eq. 9, C_u + M_ua q̈_a, at the state and the WBC's q̈; leaves the kinematics of
/// s.q in `data`.
Eigen::Matrix<double, 6, 1> equationNineRhs(const robot::Model& model, robot::Data& data, const WalkingState& s,
                                            const WbcOutput& out) {
  const Eigen::MatrixXd M = robot::crba(model, data, s.q);
  const Eigen::VectorXd C = robot::nonLinearEffects(model, data, s.q, s.v) - robot::gravityTerm(model, data, s.q);
  robot::forwardKinematics(model, data, s.q);
  return C.head<6>() + M.topRightCorner<6, 12>() * out.ddq.tail<12>();
}

}  // namespace

class WholeBodyTest : public SoloTest {};

TEST_F(WholeBodyTest, TheCommandSatisfiesTheFloatingBaseDynamicsAndThePyramid) {
  // RNEA (not the CRBA path the WBC uses) at the returned q̈: base rows = J_c,uᵀ f, joint rows − J_c,aᵀ f = τ_ff
  WholeBodyController wbc(model(), WbcConfig{});
  robot::Data data(model());
  robot::Matrix6X J(6, 18);
  const auto feet = robot::solo12::footFrameIds(model());
  for (unsigned seed = 1; seed <= 10; ++seed) {
    const WalkingState s = walkingState(model(), seed, seed % 2 ? Contacts{true, false, false, true}
                                                                   : Contacts{true, true, true, true});
    const WbcOutput& out = wbc.update(s.q, s.v, s.in);
    ASSERT_EQ(out.qpStatus, QpStatus::Optimal);
    Eigen::VectorXd generalized = robot::rnea(model(), data, s.q, s.v, out.ddq);
    robot::forwardKinematics(model(), data, s.q);
    for (int i = 0; i < 4; ++i) {
      robot::frameJacobian(model(), data, feet[i], ReferenceFrame::LOCAL_WORLD_ALIGNED, J);
      generalized -= J.topRows<3>().transpose() * out.forces[i];
      const Eigen::Vector3d& f = out.forces[i];
      if (!s.in.contacts[i]) {
        EXPECT_EQ(f.norm(), 0.0);
        continue;
      }
      EXPECT_LE(std::abs(f.x()), 0.9 * f.z() + 1e-9);
      EXPECT_LE(std::abs(f.y()), 0.9 * f.z() + 1e-9);
      EXPECT_GE(f.z(), -1e-9);
      EXPECT_LE(f.z(), 35.0 + 1e-9);
    }
    EXPECT_LT(generalized.head<6>().norm(), 1e-9) << seed;
    EXPECT_LT((generalized.tail<12>() - out.tau).norm(), 1e-9) << seed;
  }
}

TEST_F(WholeBodyTest, StanceFeetStayStillWhenTheBaseMovesAtTheReference) {
  // v* (joints) with the base at the reference twist keeps the stance feet still in the world
  WholeBodyController wbc(model(), WbcConfig{});
  WalkingState s = walkingState(model(), 3, Contacts{true, true, true, true});
  const WbcOutput& out = wbc.update(s.q, s.v, s.in);
  const robot::Matrix3 R = robot::basePlacement(s.q).R;
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  Eigen::VectorXd vCmd(18);
  vCmd << R.transpose() * (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::Vector3d(0.4, 0.1, 0.0)),
      R.transpose() * Eigen::Vector3d(0, 0, 0.3), out.v;
  robot::Data data(model());
  robot::forwardKinematics(model(), data, s.q, vCmd);
  for (int id : robot::solo12::footFrameIds(model())) {
    // to the damping of the pseudo-inverse (λ² = 1e-6): a relative 2e-4 of the 0.41 m/s base speed
    EXPECT_LT(robot::frameVelocity(model(), data, id, ReferenceFrame::LOCAL_WORLD_ALIGNED).v.norm(), 1e-4);
  }
}

TEST_F(WholeBodyTest, SwingLegTargetsPutTheFootOnItsTarget) {
  // q* of a swing leg is a Newton step of its own IK: the 1.3 cm error shrinks to its second-order rest
  WholeBodyController wbc(model(), WbcConfig{});
  const WalkingState s = walkingState(model(), 5);
  const WbcOutput& out = wbc.update(s.q, s.v, s.in);
  robot::ConfigVector qStar = s.q;
  qStar.tail<12>() = out.q;
  robot::Data data(model());
  robot::forwardKinematics(model(), data, qStar);
  const auto feet = robot::solo12::footFrameIds(model());
  for (int i : {1, 2}) {  // FR, HL in swing
    EXPECT_LT((data.oMf[feet[i]].p - s.in.feetPosition[i]).norm(), 0.1 * 0.0132) << i;
  }
  EXPECT_EQ((out.q - s.q.tail<12>()).segment<3>(3).norm() > 1e-3, true);
}

TEST_F(WholeBodyTest, AtRestLevelAndOnTargetTheIkAsksForNothing) {
  WholeBodyController wbc(model(), WbcConfig{});
  const robot::ConfigVector q = robot::solo12::standingConfiguration(model(), robot::solo12::qInit());
  const Eigen::VectorXd v = Eigen::VectorXd::Zero(18);
  WbcInput in;
  in.contacts = {true, true, true, true};
  for (auto& f : in.forces) f = Eigen::Vector3d(0, 0, 24.5 / 4);
  const WbcOutput& out = wbc.update(q, v, in);
  EXPECT_LT(out.ddq.tail<12>().norm(), 1e-6);
  EXPECT_LT((out.q - robot::solo12::qInit()).norm(), 1e-9);
  EXPECT_LT(out.v.norm(), 1e-9);
  // and the feed-forward torques are the standing torques (the forces carry the weight)
  EXPECT_LT((out.tau - robot::solo12::standingTorques(model(), robot::solo12::qInit())).norm(), 0.05);
}

TEST_F(WholeBodyTest, CompensationSolvesEquationNineAndCanBeSwitchedOff) {
  // four feet in stance: J_c,uᵀ is 6 × 12 of full rank, so J_c,uᵀ f_comp = C_u + M_ua q̈_a holds exactly
  const WalkingState s = walkingState(model(), 8, Contacts{true, true, true, true});
  WholeBodyController on(model(), WbcConfig{});
  const WbcOutput out = on.update(s.q, s.v, s.in);
  robot::Data data(model());
  const Eigen::Matrix<double, 6, 1> rhs = equationNineRhs(model(), data, s, out);
  robot::Matrix6X J(6, 18);
  Eigen::Matrix<double, 6, 1> lhs = Eigen::Matrix<double, 6, 1>::Zero();
  const auto feet = robot::solo12::footFrameIds(model());
  for (int i = 0; i < 4; ++i) {
    robot::frameJacobian(model(), data, feet[i], ReferenceFrame::LOCAL_WORLD_ALIGNED, J);
    lhs += J.topLeftCorner<3, 6>().transpose() * out.compensation[i];
  }
  EXPECT_GT(rhs.norm(), 0.01);
  EXPECT_LT((lhs - rhs).norm(), 1e-6 * rhs.norm());
  WbcConfig config;
  config.compensation = false;
  WholeBodyController off(model(), config);
  const WbcOutput& outOff = off.update(s.q, s.v, s.in);
  for (const auto& f : outOff.compensation) EXPECT_EQ(f.norm(), 0.0);
}

TEST_F(WholeBodyTest, CompensationIsTheLeastSquaresSolutionWithTheTrotsTwoStanceFeet) {
  // a diagonal pair (FL + HR) in stance: two point forces make no moment about the line through them, so
  // J_c,uᵀ (6 × 6) has rank 5 and eq. 9 is solved in the least-squares sense by the pseudo-inverse: the
  // residual is orthogonal to what the feet can produce (J_c,u r = 0), f_comp is in the range of J_c,u
  // (minimum norm), and what is left is the one direction the pair cannot act in
  for (const Contacts contacts : {Contacts{true, false, false, true}, Contacts{false, true, true, false}}) {
    const WalkingState s = walkingState(model(), 9, contacts);
    WholeBodyController wbc(model(), WbcConfig{});
    const WbcOutput out = wbc.update(s.q, s.v, s.in);
    robot::Data data(model());
    const Eigen::Matrix<double, 6, 1> rhs = equationNineRhs(model(), data, s, out);
    robot::Matrix6X J(6, 18);
    Eigen::Matrix<double, 6, 6> Jcu;  // J_c,u of the two stance feet (rows: foot, axis)
    Eigen::Matrix<double, 6, 1> fcomp;
    const auto feet = robot::solo12::footFrameIds(model());
    int j = 0;
    for (int i = 0; i < 4; ++i) {
      if (!contacts[i]) {
        EXPECT_EQ(out.compensation[i].norm(), 0.0);  // none on the swing feet
        continue;
      }
      robot::frameJacobian(model(), data, feet[i], ReferenceFrame::LOCAL_WORLD_ALIGNED, J);
      Jcu.middleRows<3>(3 * j) = J.topLeftCorner<3, 6>();
      fcomp.segment<3>(3 * j++) = out.compensation[i];
    }
    const Eigen::Matrix<double, 6, 1> residual = Jcu.transpose() * fcomp - rhs;
    EXPECT_GT(rhs.norm(), 0.01);
    EXPECT_LT((Jcu * residual).norm(), 1e-6 * rhs.norm());  // the normal equations
    Eigen::JacobiSVD<Eigen::Matrix<double, 6, 6>> svd(Jcu, Eigen::ComputeFullU | Eigen::ComputeFullV);
    EXPECT_LT(svd.singularValues()[5], 1e-9 * svd.singularValues()[0]);  // rank 5
    EXPECT_LT(std::abs(svd.matrixU().col(5).dot(fcomp)), 1e-6 * fcomp.norm());  // in the range of J_c,u
    // the residual is the one generalised base force the two feet cannot make (J_c,u's null direction)
    const Eigen::Matrix<double, 6, 1> nullDirection = svd.matrixV().col(5);
    EXPECT_LT((residual - nullDirection.dot(residual) * nullDirection).norm(), 1e-6 * rhs.norm());
  }
}

TEST(WbcConfig, BadValuesAreNamed) {
  try {
    robot::config::parse<WbcConfig>("kp: -1\n", "wbc.yaml");
    FAIL();
  } catch (const robot::config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("wbc.yaml: key 'kp' = -1"), std::string::npos) << e.what();
  }
  EXPECT_THROW(robot::config::parse<WbcConfig>("compensate: true\n"), robot::config::ConfigError);
}
