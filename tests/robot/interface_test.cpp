#include "robot/interface.hpp"

#include <gtest/gtest.h>

#include <limits>

using namespace robot;

TEST(Interface, PdLawIsSaturatedAtTheEffortLimit) {
  JointCommand cmd;
  cmd.q.setConstant(1.0);
  cmd.kp.setConstant(3.0);
  cmd.kd.setConstant(0.3);
  cmd.tau.setConstant(0.1);
  const JointVector q = JointVector::Constant(0.9), v = JointVector::Constant(1.0), limit = JointVector::Constant(2.5);
  const JointVector tau = pdTorques(cmd, q, v, limit);
  EXPECT_NEAR(tau[0], 3.0 * 0.1 - 0.3 * 1.0 + 0.1, 1e-15);
  cmd.kp.setConstant(100.0);
  EXPECT_DOUBLE_EQ(pdTorques(cmd, q, v, limit)[3], 2.5);
  cmd.q.setConstant(-1.0);
  EXPECT_DOUBLE_EQ(pdTorques(cmd, q, v, limit)[3], -2.5);
}

TEST(Interface, DampingModeHasNoStiffnessNorFeedForward) {
  const JointCommand cmd = JointCommand::damping(0.1);
  EXPECT_TRUE(cmd.kp.isZero());
  EXPECT_TRUE(cmd.tau.isZero());
  EXPECT_TRUE((cmd.kd.array() == 0.1).all());
}

TEST(Interface, InvalidCommandsNameTheField) {
  JointCommand cmd;
  EXPECT_NO_THROW(checkCommand(cmd));
  cmd.kd[7] = -1.0;
  try {
    checkCommand(cmd);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("kd[7] = -1"), std::string::npos) << e.what();
  }
  cmd.kd[7] = 0.0;
  cmd.q[0] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(checkCommand(cmd), std::invalid_argument);
}
