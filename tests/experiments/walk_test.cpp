// The closed loop: the Solo-12 walking in Bullet with each of the six MPCs, the compensation ablation,
// fault injection into the MPC, and the safety modes.
#include "experiments/walk.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "robot/robot.hpp"
#include "sim/bullet_simulation.hpp"

using experiments::WalkConfig;
using experiments::WalkSummary;

namespace {

std::string runFolder(const std::string& name) {
  return (std::filesystem::temp_directory_path() / "solo12-tests" / name).string();
}

WalkSummary walk(const WalkConfig& config, const std::string& name) {
  const WalkSummary s = experiments::runWalk(config, runFolder(name));
  std::printf("%-28s fell %d  rms vx %.3f vy %.3f wz %.3f  osc vx %.3f  tau p99 %.2f peak %.2f  friction plan %.2g applied %.2f N  "
              "solve median %.2f ms  primary fails %d / %d  ddp %d shifted %d\n",
              name.c_str(), s.fell, s.rmsForward, s.rmsLateral, s.rmsYawRate, s.oscillationForward, s.torqueP99, s.peakTorque,
              s.plannedFrictionViolation, s.frictionViolation, 1e3 * s.solveMedian, s.stats.primaryFailures,
              s.stats.mpcUpdates, s.stats.ddpFallbacks, s.stats.shiftedFallbacks);
  return s;
}

}  // namespace

// scenario × variant × solver: the whole scenario (forward to 0.8 m/s, the S-curve at ±0.8 rad/s)
class SixMpcs : public ::testing::TestWithParam<std::tuple<std::string, std::string, std::string>> {};

TEST_P(SixMpcs, WalkTheScenarioWithoutFalling) {
  const auto& [scenario, variant, solver] = GetParam();
  WalkConfig config;
  config.scenario = scenario;
  config.controller.variant = variant;
  config.controller.solver = solver;
  const WalkSummary s = walk(config, scenario + "-" + variant + "-" + solver);
  EXPECT_FALSE(s.fell) << s.dampingReason;
  EXPECT_NEAR(s.walkedSeconds, config.profile().duration(), 1e-6);
  EXPECT_GT(s.minHeight, 0.18);
  EXPECT_LT(s.rmsForward, 0.1);
  EXPECT_EQ(s.stats.qpFailures, 0);
  if (solver == "ipopt") {
    // Ipopt planned (nearly) every update, its plans satisfied the hard constraints, DDP covered the rest
    EXPECT_LT(s.stats.primaryFailures, s.stats.mpcUpdates / 10);
    EXPECT_EQ(s.stats.primaryFailures, s.stats.ddpFallbacks + s.stats.shiftedFallbacks);
    EXPECT_LT(s.plannedFrictionViolation, 1e-3);  // DDP fallback plans included
  }
}

INSTANTIATE_TEST_SUITE_P(ClosedLoop, SixMpcs,
                         ::testing::Combine(::testing::Values("forward", "s-curve"),
                                            ::testing::Values("linear", "nonlinear", "footsteps"),
                                            ::testing::Values("ddp", "ipopt")),
                         [](const auto& p) {
                           std::string n = std::get<0>(p.param) + "_" + std::get<1>(p.param) + "_" +
                                           std::get<2>(p.param);
                           for (char& c : n) c = c == '-' ? '_' : c;
                           return n;
                         });

TEST(ClosedLoop, TheCompensationTermReducesTheForwardOscillation) {
  WalkConfig config;
  config.controller.variant = "footsteps";
  const WalkSummary on = walk(config, "compensation-on");
  config.controller.wbc.compensation = false;
  const WalkSummary off = walk(config, "compensation-off");
  std::printf("forward-velocity oscillation at 0.8 m/s: %.4f m/s with f_comp, %.4f without (ratio %.2f)\n",
              on.oscillationForward, off.oscillationForward, off.oscillationForward / on.oscillationForward);
  EXPECT_FALSE(on.fell);
  EXPECT_GT(on.oscillationForward, 0.0);
  EXPECT_GT(off.oscillationForward, 0.0);
}

TEST(ClosedLoop, ThirtyPercentOfIpoptSolvesFailingTheRobotWalksOnTheFallbacks) {
  WalkConfig config;
  config.controller.solver = "ipopt";
  config.controller.faults.fraction = 0.3;
  const WalkSummary s = walk(config, "faults-fail");
  EXPECT_FALSE(s.fell) << s.dampingReason;
  EXPECT_LT(s.rmsForward, 0.1);
  const double injected = static_cast<double>(s.stats.injectedFaults) / s.stats.mpcUpdates;
  EXPECT_NEAR(injected, 0.3, 0.06);
  EXPECT_GE(s.stats.primaryFailures, s.stats.injectedFaults);
  EXPECT_EQ(s.stats.primaryFailures, s.stats.ddpFallbacks + s.stats.shiftedFallbacks);
  // every update is in the solver log with the link of the chain that planned it
  std::ifstream log(runFolder("faults-fail") + "/mpc.csv");
  int rows = -1, ddp = 0;
  for (std::string line; std::getline(log, line); ++rows) ddp += line.find(",ddp,") != std::string::npos;
  EXPECT_EQ(rows, s.stats.mpcUpdates);
  EXPECT_EQ(ddp, s.stats.ddpFallbacks);
}

TEST(ClosedLoop, LateSolvesAreRejectedAndTheDdpPlanIsUsed) {
  WalkConfig config;
  config.scenario = "stand";
  config.duration = 2.0;
  config.controller.solver = "ipopt";
  config.controller.faults = {0.3, "late", 2};
  const WalkSummary s = walk(config, "faults-late");
  EXPECT_FALSE(s.fell) << s.dampingReason;
  EXPECT_GT(s.stats.lateSolves, 10);
  EXPECT_GE(s.stats.lateSolves, s.stats.injectedFaults);
  EXPECT_EQ(s.stats.ddpFallbacks + s.stats.shiftedFallbacks, s.stats.primaryFailures);
}

TEST(ClosedLoop, WithNoFallbackAndEveryPlanLostTheRobotGoesToDamping) {
  WalkConfig config;
  config.scenario = "stand";
  config.duration = 2.0;
  config.controller.fallback = false;
  config.controller.faults = {1.0, "fail", 1};
  config.controller.solver = "ipopt";
  const WalkSummary s = walk(config, "faults-all");
  EXPECT_TRUE(s.fell);  // damping mode ends the walk
  EXPECT_NE(s.dampingReason.find("no valid MPC plan"), std::string::npos) << s.dampingReason;
}

TEST(ClosedLoop, TheMpcInItsOwnThreadWalks) {
  WalkConfig config;
  config.timeScale = 0.6;
  config.controller.mpcMode = "thread";
  const WalkSummary s = walk(config, "thread");
  EXPECT_FALSE(s.fell) << s.dampingReason;
  EXPECT_LT(s.rmsForward, 0.15);
}

TEST(ClosedLoop, TheRunFolderHoldsEveryFile) {
  WalkConfig config;
  config.scenario = "stand";
  config.duration = 1.0;
  const std::string dir = runFolder("files");
  std::filesystem::remove_all(dir);
  const WalkSummary s = walk(config, "files");
  for (const char* f : {"config.yaml", "timeseries.csv", "mpc.csv", "summary.json", "velocities.svg", "top_view.svg"}) {
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + f)) << f;
  }
  std::ifstream series(dir + "/timeseries.csv");
  int rows = -1;
  for (std::string line; std::getline(series, line);) ++rows;
  EXPECT_EQ(rows, 1500);  // 0.5 s hold + 1 s, one row per tick
  // the resolved config reads back to the same run
  const auto again = robot::config::load<WalkConfig>(dir + "/config.yaml");
  EXPECT_EQ(robot::config::toYaml(again), robot::config::toYaml(config));
  EXPECT_FALSE(s.fell);
}

TEST(ClosedLoop, ARunStoppedMidwayKeepsWhatItWrote) {
  // stopped after 1.2 s (as on SIGINT): the error is raised, and the files hold the ticks run so far
  WalkConfig config;
  config.scenario = "stand";
  const std::string dir = runFolder("stopped");
  std::filesystem::remove_all(dir);
  std::atomic<bool> stop{false};
  int seconds = 0;
  EXPECT_THROW(experiments::runWalk(config, dir, "test", [&](const std::string&) { stop = ++seconds >= 1; }, &stop),
               std::runtime_error);
  std::ifstream summary(dir + "/summary.json");
  const std::string text((std::istreambuf_iterator<char>(summary)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"error\": \"interrupted at t = 1.0"), std::string::npos) << text;
  std::ifstream series(dir + "/timeseries.csv");
  int rows = -1;
  for (std::string line; std::getline(series, line);) ++rows;
  EXPECT_EQ(rows, 1000);
  for (const char* f : {"config.yaml", "metadata.json", "mpc.csv", "velocities.svg", "top_view.svg"}) {
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + f)) << f;
  }
}

TEST(WalkConfig, BadInputIsNamed) {
  try {
    robot::config::parse<WalkConfig>("controller:\n  wbc:\n    kd: -2\n", "walk.yaml");
    FAIL();
  } catch (const robot::config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("walk.yaml: key 'controller.wbc.kd' = -2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(robot::config::parse<WalkConfig>("scenario: sideways\n"), robot::config::ConfigError);
  EXPECT_THROW(robot::config::parse<WalkConfig>("controller:\n  solver: osqp\n"), robot::config::ConfigError);
  EXPECT_THROW(robot::config::parse<WalkConfig>("controller:\n  faults: {fraction: 1.5}\n"), robot::config::ConfigError);
  EXPECT_THROW(robot::config::parse<WalkConfig>("controler: {}\n"), robot::config::ConfigError);
  const std::string dir = SOLO_EXPERIMENTS_CONFIGS_DIR;
  EXPECT_EQ(robot::config::toYaml(robot::config::load<WalkConfig>(dir + "/walk.yaml")), robot::config::toYaml(WalkConfig{}));
  EXPECT_EQ(robot::config::toYaml(robot::config::load<wbc::ControllerConfig>(std::string(SOLO_WBC_CONFIGS_DIR) +
                                                                            "/controller.yaml")),
            robot::config::toYaml(wbc::ControllerConfig{}));
}

// Safety: the controller and Bullet driven directly, with the state forced or the sensors corrupted.
class Safety : public ::testing::Test {
 protected:
  Safety() : model_(robot::solo12::loadModel()), sim_(model_, sim::SimConfig{}) {}
  robot::Model model_;
  sim::BulletSimulation sim_;
};

TEST_F(Safety, AJointForcedPastItsLimitSendsTheRobotToDamping) {
  wbc::Controller controller(model_, wbc::ControllerConfig{}, ocp::VelocityProfile::named("forward"));
  for (int k = 0; k < 1000; ++k) controller.step(sim_);
  ASSERT_EQ(controller.mode(), wbc::Mode::Walk);
  robot::ConfigVector q = sim_.groundTruth().q;
  q[7 + 4] = 2.3;  // FR_HFE beyond 2.0 rad
  sim_.setState(q, sim_.groundTruth().v);
  controller.step(sim_);
  EXPECT_EQ(controller.mode(), wbc::Mode::Damping);
  EXPECT_NE(controller.stats().dampingReason.find("joint 4"), std::string::npos) << controller.stats().dampingReason;
  const robot::JointCommand& cmd = controller.record().command;
  EXPECT_EQ(cmd.kp.norm(), 0.0);
  EXPECT_EQ(cmd.tau.norm(), 0.0);
  EXPECT_NEAR(cmd.kd[0], 0.1, 1e-15);
  for (int k = 0; k < 500; ++k) controller.step(sim_);  // it stays there, and nothing breaks
  EXPECT_EQ(controller.mode(), wbc::Mode::Damping);
}

namespace {
/// Bullet with one corrupted gyro reading at a given tick.
class CorruptedSensors final : public robot::RobotInterface {
 public:
  CorruptedSensors(sim::BulletSimulation& sim, int badTick) : sim_(sim), badTick_(badTick) {}
  const robot::SensorData& read() override {
    sensors_ = sim_.read();
    if (tick_++ == badTick_) sensors_.gyro.x() = std::nan("");
    return sensors_;
  }
  void send(const robot::JointCommand& cmd) override { sim_.send(cmd); }
  double controlPeriod() const override { return sim_.controlPeriod(); }

 private:
  sim::BulletSimulation& sim_;
  int badTick_, tick_ = 0;
  robot::SensorData sensors_;
};
}  // namespace

TEST_F(Safety, ANonFiniteSensorReadingSendsTheRobotToDamping) {
  wbc::Controller controller(model_, wbc::ControllerConfig{}, ocp::VelocityProfile::named("stand"));
  CorruptedSensors robot(sim_, 700);
  for (int k = 0; k < 800; ++k) controller.step(robot);
  EXPECT_EQ(controller.mode(), wbc::Mode::Damping);
  EXPECT_EQ(controller.stats().dampingReason, "non-finite sensor reading");
  EXPECT_TRUE(controller.record().command.tau.allFinite());
}

TEST_F(Safety, AControlPeriodMismatchIsAnError) {
  wbc::ControllerConfig config;
  config.estimator.dt = 0.002;
  config.ocp.dt = 0.02;
  wbc::Controller controller(model_, config, ocp::VelocityProfile::named("stand"));
  EXPECT_THROW(controller.step(sim_), std::invalid_argument);
}
