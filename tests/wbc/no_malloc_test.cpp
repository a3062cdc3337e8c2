// The WBC runs at 1 kHz: its QP, swing trajectories, the whole-body controller and the controller's
// tick (estimator, gait, MPC update, WBC) do not allocate. Built against wbc_nomalloc.
#include <gtest/gtest.h>

#include "support/allocation_guard.hpp"
#include "robot/robot.hpp"
#include "wbc/controller.hpp"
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

TEST(NoMalloc, TheWholeBodyControllerDoesNotAllocate) {
  const robot::Model model = robot::solo12::loadModel();
  WholeBodyController wbc(model, WbcConfig{});
  const robot::ConfigVector q = robot::solo12::standingConfiguration(model, robot::solo12::qInit());
  std::srand(3);
  const Eigen::VectorXd v = 0.2 * Eigen::VectorXd::Random(18);
  WbcInput in;
  in.contacts = {true, false, false, true};
  in.forces = {Eigen::Vector3d(1, 0, 12), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 0, 12)};
  in.feetPosition = {Eigen::Vector3d::Zero(), Eigen::Vector3d(0.2, -0.15, 0.03), Eigen::Vector3d(-0.2, 0.15, 0.03),
                     Eigen::Vector3d::Zero()};
  long count = 0;
  {
    testing_support::NoMallocScope guard;
    for (int k = 0; k < 10; ++k) wbc.update(q, v, in);
    count = guard.count();
  }
  EXPECT_EQ(wbc.output().qpStatus, QpStatus::Optimal);
  EXPECT_EQ(count, 0);
}

namespace {
/// A robot standing still: fixed readings at q_init, commands checked and dropped.
class StandingRobot final : public robot::RobotInterface {
 public:
  StandingRobot() { sensors_.q = robot::solo12::qInit(); }
  const robot::SensorData& read() override {
    sensors_.accelerometer = Eigen::Vector3d(0, 0, 9.81);
    sensors_.time += 0.001;
    return sensors_;
  }
  void send(const robot::JointCommand& cmd) override { robot::checkCommand(cmd); }
  double controlPeriod() const override { return 0.001; }

 private:
  robot::SensorData sensors_;
};
}  // namespace

TEST(NoMalloc, AControllerTickWithItsMpcUpdateDoesNotAllocate) {
  const robot::Model model = robot::solo12::loadModel();
  ControllerConfig config;
  config.hold = 0.0;
  Controller controller(model, config, ocp::VelocityProfile::named("forward"));
  StandingRobot robot;
  for (int k = 0; k < 100; ++k) controller.step(robot);  // warm: the plan buffers reach their sizes
  long count = 0;
  {
    testing_support::NoMallocScope guard;
    for (int k = 0; k < 100; ++k) controller.step(robot);  // five MPC updates
    count = guard.count();
  }
  EXPECT_EQ(controller.mode(), Mode::Walk);
  EXPECT_EQ(controller.stats().mpcUpdates, 10);
  EXPECT_EQ(count, 0);
}
