// The closed loop: the Solo-12 walking in Bullet with each of the six MPCs, the compensation ablation,
// fault injection into the MPC, and the safety modes.
#include "experiments/walk.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <thread>

#include "experiments/hardware.hpp"
#include "experiments/study.hpp"
#include "robot/robot.hpp"
#include "sim/bullet_simulation.hpp"
#include "support/scratch.hpp"

using experiments::WalkConfig;
using experiments::WalkSummary;

namespace {

std::string runFolder(const std::string& name) {
  return testing_support::scratchPath(name);
}

WalkSummary walk(const WalkConfig& config, const std::string& name) {
  const WalkSummary s = experiments::runWalk(config, runFolder(name));
  std::printf("%-28s fell %d  rms vx %.3f vy %.3f wz %.3f  osc vx %.3f roll %.3f pitch %.3f  tau p99 %.2f peak %.2f  "
              "friction plan %.2g applied %.2f N  solve median %.2f ms (modelled %.2f)  primary fails %d / %d  ddp %d shifted %d\n",
              name.c_str(), s.fell, s.rmsForward, s.rmsLateral, s.rmsYawRate, s.oscillationForward, s.oscillationRoll,
              s.oscillationPitch, s.torqueP99, s.peakTorque, s.plannedFrictionViolation, s.frictionViolation,
              1e3 * s.solveMedian, 1e3 * s.solveModelMedian, s.stats.primaryFailures, s.stats.mpcUpdates,
              s.stats.ddpFallbacks, s.stats.shiftedFallbacks);
  return s;
}

}  // namespace

namespace {

// The whole scenario (forward to 0.8 m/s, the S-curve at ±0.8 rad/s) walked with `solver` in `mode`.
void expectTheScenarioWalked(const std::string& scenario, const std::string& variant, const std::string& solver,
                             const std::string& mode) {
  WalkConfig config;
  config.scenario = scenario;
  config.controller.variant = robot::config::fromName<ocp::Variant>(variant, "variant");
  config.controller.solver = robot::config::fromName<wbc::Solver>(solver, "solver");
  config.controller.mpcMode = robot::config::fromName<wbc::MpcMode>(mode, "mpc_mode");
  const WalkSummary s = walk(config, scenario + "-" + variant + "-" + solver + (mode == "sync" ? "" : "-" + mode));
  EXPECT_FALSE(s.fell) << s.dampingReason;
  EXPECT_NEAR(s.walkedSeconds, config.profile().duration(), 1e-6);
  EXPECT_GT(s.minHeight, 0.18);
  EXPECT_LT(s.rmsForward, 0.1);
  EXPECT_EQ(s.stats.qpFailures, 0);
  if (solver != "ddp") {
    // the constrained primary planned (nearly) every update; the penalty DDP covered the rest
    EXPECT_LT(s.stats.primaryFailures, s.stats.mpcUpdates / 10);
    EXPECT_EQ(s.stats.primaryFailures, s.stats.ddpFallbacks + s.stats.shiftedFallbacks);
  }
  if (solver == "ipopt") {
    EXPECT_LT(s.plannedFrictionViolation, 1e-3);  // its plans hold the cone; DDP fallback plans included
  }
}

using WalkCase = std::tuple<std::string, std::string, std::string>;
std::string walkCaseName(const ::testing::TestParamInfo<WalkCase>& p) {
  std::string n = std::get<0>(p.param) + "_" + std::get<1>(p.param) + "_" + std::get<2>(p.param);
  for (char& c : n) c = c == '-' ? '_' : c;
  return n;
}

}  // namespace

// scenario × variant × solver, the MPC in sync
class SixMpcs : public ::testing::TestWithParam<WalkCase> {};

TEST_P(SixMpcs, WalkTheScenarioWithoutFalling) {
  const auto& [scenario, variant, solver] = GetParam();
  expectTheScenarioWalked(scenario, variant, solver, "sync");
}

INSTANTIATE_TEST_SUITE_P(ClosedLoop, SixMpcs,
                         ::testing::Combine(::testing::Values("forward", "s-curve"),
                                            ::testing::Values("linear", "nonlinear", "footsteps"),
                                            ::testing::Values("ddp", "ipopt")),
                         walkCaseName);

// The constrained DDP as the primary (its fallback: the penalty DDP), in both MPC modes: scenario ×
// variant × mode, the 12 reproduction walks of the other solvers.
class ConstrainedDdpWalks : public ::testing::TestWithParam<WalkCase> {};

TEST_P(ConstrainedDdpWalks, WalkTheScenarioWithoutFalling) {
  const auto& [scenario, variant, mode] = GetParam();
  expectTheScenarioWalked(scenario, variant, "al-ddp", mode);
}

INSTANTIATE_TEST_SUITE_P(ClosedLoop, ConstrainedDdpWalks,
                         ::testing::Combine(::testing::Values("forward", "s-curve"),
                                            ::testing::Values("linear", "nonlinear", "footsteps"),
                                            ::testing::Values("sync", "thread")),
                         walkCaseName);

TEST(ClosedLoop, TheCompensationTermHalvesTheForwardOscillation) {
  // the paper's Fig. 4 with its MPC state (mpc_state: base) and Solo-12's sensor noise: f_comp divides
  // the forward-velocity oscillation at 0.8 m/s by 2.17 (measured, deterministic). With the whole
  // robot's CoM as the MPC state the centroidal model already predicts what the legs do to it and
  // f_comp counts the legs twice: the ratio falls to 1.48. The roll oscillation grows with f_comp in
  // both (docs/wbc.md shows why).
  for (const char* state : {"base", "com"}) {
    WalkConfig config;
    config.controller.variant = ocp::Variant::Footsteps;
    config.controller.mpcState = robot::config::fromName<wbc::MpcState>(state, "mpc_state");
    const WalkSummary on = walk(config, std::string("compensation-on-") + state);
    config.controller.wbc.compensation = false;
    const WalkSummary off = walk(config, std::string("compensation-off-") + state);
    const double ratio = off.oscillationForward / on.oscillationForward;
    std::printf("mpc_state %s: forward-velocity oscillation %.4f m/s with f_comp, %.4f without (ratio %.2f); "
                "roll %.4f / %.4f rad\n", state, on.oscillationForward, off.oscillationForward, ratio,
                on.oscillationRoll, off.oscillationRoll);
    EXPECT_FALSE(on.fell);
    EXPECT_FALSE(off.fell);
    if (std::string(state) == "base") {
      EXPECT_GT(ratio, 2.0);
    } else {
      EXPECT_GT(ratio, 1.3);  // a compensation term that did nothing would give 1
      EXPECT_LT(ratio, 2.0);
    }
  }
}

// Either constrained primary (Ipopt, the constrained DDP) sits in the same chain: its failures go to the
// penalty DDP.
class FailingPrimary : public ::testing::TestWithParam<std::string> {};

TEST_P(FailingPrimary, ThirtyPercentOfItsSolvesFailingTheRobotWalksOnTheFallbacks) {
  WalkConfig config;
  config.controller.solver = robot::config::fromName<wbc::Solver>(GetParam(), "solver");
  config.controller.faults.fraction = 0.3;
  const std::string name = "faults-fail-" + GetParam();
  const WalkSummary s = walk(config, name);
  EXPECT_FALSE(s.fell) << s.dampingReason;
  EXPECT_LT(s.rmsForward, 0.1);
  const double injected = static_cast<double>(s.stats.injectedFaults) / s.stats.mpcUpdates;
  EXPECT_NEAR(injected, 0.3, 0.06);
  EXPECT_GE(s.stats.primaryFailures, s.stats.injectedFaults);
  // the DDP backup planned every failed update (a backup that never plans would leave them shifted)
  EXPECT_EQ(s.stats.ddpFallbacks, s.stats.primaryFailures);
  EXPECT_EQ(s.stats.shiftedFallbacks, 0);
  // every update is in the solver log with the link of the chain that planned it
  std::ifstream log(runFolder(name) + "/mpc.csv");
  int rows = -1, ddp = 0;
  for (std::string line; std::getline(log, line); ++rows) ddp += line.find(",ddp,") != std::string::npos;
  EXPECT_EQ(rows, s.stats.mpcUpdates);
  EXPECT_EQ(ddp, s.stats.ddpFallbacks);
}

INSTANTIATE_TEST_SUITE_P(ClosedLoop, FailingPrimary, ::testing::Values("ipopt", "al-ddp"),
                         [](const auto& p) { return p.param == "al-ddp" ? std::string("al_ddp") : p.param; });

TEST(ClosedLoop, LateSolvesAreRejectedAndTheDdpPlanIsUsed) {
  WalkConfig config;
  config.scenario = "stand";
  config.duration = 2.0;
  config.controller.solver = wbc::Solver::Ipopt;
  config.controller.faults = {0.3, wbc::FaultMode::Late, 2};
  const WalkSummary s = walk(config, "faults-late");
  EXPECT_FALSE(s.fell) << s.dampingReason;
  EXPECT_GT(s.stats.lateSolves, 10);
  EXPECT_GE(s.stats.lateSolves, s.stats.injectedFaults);
  EXPECT_EQ(s.stats.ddpFallbacks, s.stats.primaryFailures);  // each late plan replaced by the DDP's
  EXPECT_EQ(s.stats.shiftedFallbacks, 0);

}

TEST(ClosedLoop, WithNoFallbackAndEveryPlanLostTheRobotGoesToDamping) {
  WalkConfig config;
  config.scenario = "stand";
  config.duration = 2.0;
  config.controller.fallback = false;
  config.controller.faults = {1.0, wbc::FaultMode::Fail, 1};
  config.controller.solver = wbc::Solver::Ipopt;
  const WalkSummary s = walk(config, "faults-all");
  EXPECT_TRUE(s.fell);  // damping mode ends the walk
  EXPECT_NE(s.dampingReason.find("no valid MPC plan"), std::string::npos) << s.dampingReason;
}

// Where Ipopt misses every update (an injected failure each time), the chain delivers exactly what the
// DDP MPC alone delivers: the same time series, byte for byte, through a 2.5 N·s lateral push, in sync
// and in thread mode. (The fallback is solved on every update from its own warm start: Ipopt's misses
// do not touch it.)
TEST(ClosedLoop, WhereIpoptMissesEveryUpdateTheHybridWalksAsDdpAlone) {
  for (const wbc::MpcMode mode : {wbc::MpcMode::Sync, wbc::MpcMode::Thread}) {
    WalkConfig config;
    config.scenario = "stand";
    config.duration = 2.5;
    config.controller.variant = ocp::Variant::Footsteps;
    config.controller.mpcMode = mode;
    sim::PushConfig push;
    push.time = 1.57;
    push.impulse = robot::Vector3(0.0, 2.5, 0.0);
    config.sim.pushes = {push};
    WalkConfig hybrid = config;
    config.controller.solver = wbc::Solver::Ddp;
    hybrid.controller.solver = wbc::Solver::Ipopt;
    hybrid.controller.faults = {1.0, wbc::FaultMode::Fail, 1};
    const std::string name = std::string("hybrid-as-ddp-") + robot::config::name(mode);
    const WalkSummary alone = walk(config, name + "-ddp");
    const WalkSummary chain = walk(hybrid, name + "-hybrid");
    EXPECT_EQ(chain.stats.ddpFallbacks, chain.stats.mpcUpdates);
    EXPECT_EQ(alone.fell, chain.fell);
    auto read = [](const std::string& path) {
      std::ifstream in(path);
      return std::string(std::istreambuf_iterator<char>(in), {});
    };
    const std::string a = read(runFolder(name + "-ddp") + "/timeseries.csv");
    EXPECT_GT(a.size(), 100000u);
    EXPECT_TRUE(a == read(runFolder(name + "-hybrid") + "/timeseries.csv")) << robot::config::name(mode);
  }
}

// A kinematic limit the robot cannot reach (0.16 m: the feet stand ~0.2 m below the shoulders) at 1 m/s.
// By default Ipopt's least-violating plans would crouch, and a robot that takes them up falls (the knee at
// its limit within 0.3 s). So no recovery start follows a plan that used its elastic slacks: the warm
// starts stop at their budget, and the walk runs on the DDP fallback.
namespace {
WalkConfig unreachableLimitWalk() {
  WalkConfig config;
  config.scenario = "custom";
  config.knots = {{0.0, 0.0, 0.0, 0.0}, {2.0, 1.0, 0.0, 0.0}, {5.0, 1.0, 0.0, 0.0}, {7.0, 0.0, 0.0, 0.0}};
  config.controller.variant = ocp::Variant::Footsteps;
  config.controller.solver = wbc::Solver::Ipopt;
  config.controller.ocp.kinematicLimit = 0.16;
  return config;
}
}  // namespace

TEST(ClosedLoop, AtAnUnreachableKinematicLimitTheHybridWalksOnItsFallback) {
  const WalkSummary s = walk(unreachableLimitWalk(), "unreachable-limit");
  EXPECT_FALSE(s.fell) << s.dampingReason;
  EXPECT_GT(s.stats.ddpFallbacks, s.stats.mpcUpdates * 9 / 10);
}

// The least-violation profile (docs/ipopt.md): the height bound (auto: on at a limit no standing plan
// meets), the warm start's slacks lifted, deadline iterates within 1e-4 taken, recovery after
// least-violating plans. The plans then slow the robot instead of crouching, and it walks on Ipopt's own
// plans, their violation reported. (In sync mode; threaded, it falls: docs/controller.md.)
TEST(ClosedLoop, AtAnUnreachableKinematicLimitTheLeastViolationProfileWalksOnIpoptsPlans) {
  WalkConfig config = unreachableLimitWalk();
  config.controller.ocp.heightBound = ocp::HeightBound::Auto;
  config.controller.ipopt.liftWarmSlacks = true;
  config.controller.ipopt.feasibleAtDeadline = 1e-4;
  config.controller.ipopt.recoverAfterLeastViolation = true;
  const WalkSummary s = walk(config, "unreachable-limit-profile");
  EXPECT_FALSE(s.fell) << s.dampingReason;
  EXPECT_LE(s.stats.ddpFallbacks, s.stats.mpcUpdates / 10);
  EXPECT_GT(s.plannedKinematicViolation, 1e-3);  // least-violating plans, reported
  EXPECT_LT(s.distance, 1.5);                    // slowed: 1 m/s asked for 3 s
  // the same without the height bound: the plans crouch and the robot falls
  config.controller.ocp.heightBound = ocp::HeightBound::Off;
  EXPECT_TRUE(walk(config, "unreachable-limit-profile-no-bound").fell);
}

// Found by the study (docs/study.md; turning at 5 rad/s, seed 1): the constrained DDP's warm start,
// rolled out through the shifted gains, diverged, and its plan, 3e61 m² beyond the kinematic limit, was
// used until the feed-forward limit stopped the robot at 1.6 s. Such a rollout is no longer used and
// such an iterate is no plan (ocp::kRolloutDrift, ocp::kDivergedViolation).
TEST(ClosedLoop, TurningAtFiveRadPerSecondTheConstrainedDdpUsesNoDivergedPlan) {
  const experiments::Study study = experiments::Study::load(experiments::configsDirectory() + "/studies/study.yaml");
  const auto arm = std::find_if(study.arms.begin(), study.arms.end(), [](const auto& a) { return a.name == "al-ddp"; });
  ASSERT_NE(arm, study.arms.end());
  const experiments::StudyTrial trial =
      experiments::makeTrial(study, "evaluation", study.regime("turn"), "", *arm, study.platforms[0], 5.0, 1, 0, 0);
  const WalkSummary s = walk(robot::config::parse<WalkConfig>(trial.run.config, trial.run.id), "al-ddp-turn-5");
  EXPECT_LT(s.plannedKinematicViolation, 1.0);
  EXPECT_LT(s.plannedFrictionViolation, 1e3);
  EXPECT_NE(s.fallCause, "torque limit") << s.dampingReason;
  EXPECT_GT(s.walkedSeconds, 3.0);
}

TEST(ClosedLoop, EveryLinkOfTheFallbackChainIsReachedByInjection) {
  // primary and backup failing half the time: some updates planned by DDP, some by the shifted plan
  WalkConfig config;
  config.scenario = "stand";
  config.duration = 2.0;
  config.controller.solver = wbc::Solver::Ipopt;
  config.controller.faults.fraction = 1.0;
  config.controller.faults.backupFraction = 0.5;
  const WalkSummary s = walk(config, "faults-backup");
  EXPECT_FALSE(s.fell) << s.dampingReason;
  EXPECT_EQ(s.stats.primaryFailures, s.stats.mpcUpdates);
  EXPECT_GT(s.stats.ddpFallbacks, 10);
  EXPECT_GT(s.stats.shiftedFallbacks, 10);
  EXPECT_EQ(s.stats.ddpFallbacks + s.stats.shiftedFallbacks, s.stats.primaryFailures);
  EXPECT_EQ(s.stats.injectedBackupFaults, s.stats.shiftedFallbacks);
  // both failing from t = 1 s: the last plan is shifted for its 24 nodes, then damping
  config.controller.faults = {1.0, wbc::FaultMode::Fail, 1, 1.0, 1.0};
  const WalkSummary lost = walk(config, "faults-exhausted");
  EXPECT_TRUE(lost.fell);
  EXPECT_EQ(lost.stats.shiftedFallbacks, 24);
  EXPECT_NE(lost.dampingReason.find("no valid MPC plan for 0.48"), std::string::npos) << lost.dampingReason;
}

TEST(ClosedLoop, TheMpcInItsOwnThreadWalks) {
  WalkConfig config;
  config.timeScale = 0.6;
  config.controller.mpcMode = wbc::MpcMode::Thread;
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
  for (const char* f : {"config.yaml", "timeseries.csv", "mpc.csv", "summary.json", "velocities.svg", "top_view.svg", "replay.html"}) {
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + f)) << f;
  }
  std::ifstream series(dir + "/timeseries.csv");
  int rows = -1;
  for (std::string line; std::getline(series, line);) ++rows;
  EXPECT_EQ(rows, 1500);  // 0.5 s hold + 1 s, one row per tick
  // the top view: the footholds of every touchdown, planned and in Bullet (a circle each, and one per
  // legend entry), and the contact sequence below it
  const std::string top = testing_support::readText(dir + "/top_view.svg");
  for (const char* label : {"footholds planned", "footholds (Bullet)", "contact sequence"}) {
    EXPECT_NE(top.find(label), std::string::npos) << label;
  }
  int circles = 0;
  for (std::size_t at = top.find("<circle"); at != std::string::npos; at = top.find("<circle", at + 1)) ++circles;
  EXPECT_EQ(circles % 2, 0);
  EXPECT_GE(circles, 2 + 2 * 6);  // a trot in place, 1 s from rest: 8 touchdowns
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

// An offline plan saved by one run (or solo12_offline_trajectory) is walked again from its file: the
// same walk, byte for byte (the file is lossless); a file that does not fit is refused naming the key.
TEST(ClosedLoop, ASavedOfflinePlanIsWalkedFromItsFile) {
  WalkConfig planning;
  planning.scenario = "offline";
  planning.timeScale = 0.3;  // the forward scenario in 3 s of reference
  const std::string first = runFolder("offline-planned"), second = runFolder("offline-saved");
  const WalkSummary a = walk(planning, "offline-planned");
  WalkConfig saved = planning;
  saved.offlinePlan = first + "/offline/trajectory.csv";
  const WalkSummary b = walk(saved, "offline-saved");
  EXPECT_FALSE(a.fell);
  EXPECT_FALSE(b.fell);
  EXPECT_EQ(a.planDeviation, b.planDeviation);
  EXPECT_EQ(testing_support::readText(first + "/timeseries.csv"), testing_support::readText(second + "/timeseries.csv"));
  EXPECT_FALSE(std::filesystem::exists(second + "/offline"));  // nothing planned
  std::printf("offline plan walked from its file: plan deviation %.4f m, the same time series as planned in process\n",
              b.planDeviation);
  // the run folder's config names the plan by its absolute path
  EXPECT_EQ(robot::config::load<WalkConfig>(second + "/config.yaml").offlinePlan,
            std::filesystem::absolute(saved.offlinePlan).string());

  const auto refused = [](const WalkConfig& c) {
    try {
      c.validate();
      experiments::runWalk(c, runFolder("offline-refused"));
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  WalkConfig notOffline = saved;
  notOffline.scenario = "forward";
  EXPECT_NE(refused(notOffline).find("offline_plan"), std::string::npos);
  WalkConfig missing = saved;
  missing.offlinePlan = first + "/no-such.csv";
  EXPECT_NE(refused(missing).find("an existing trajectory.csv"), std::string::npos);
  WalkConfig otherScenario = saved;
  otherScenario.timeScale = 1.0;  // the plan is of the 3 s version
  EXPECT_NE(refused(otherScenario).find("a plan of offline_scenario 'forward'"), std::string::npos) << refused(otherScenario);
}

TEST(RunConfig, TheShippedRunYamlIsTheDefaults) {
  const std::string dir = SOLO_EXPERIMENTS_CONFIGS_DIR;
  EXPECT_EQ(robot::config::toYaml(robot::config::load<experiments::RunConfig>(dir + "/run.yaml")),
            robot::config::toYaml(experiments::RunConfig{}));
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

namespace {

std::vector<std::vector<std::string>> readCsv(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::string cell;
    std::stringstream ls(line);
    while (std::getline(ls, cell, ',')) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    rows.push_back(cells);
  }
  return rows;
}

using testing_support::readText;

WalkConfig custom(std::vector<ocp::VelocityProfile::Knot> knots) {
  WalkConfig config;
  config.scenario = "custom";
  config.knots = std::move(knots);
  return config;
}

}  // namespace

// 1.2 m/s (27 of 600 Ipopt updates failed outright before the elastic rows, the budgets and our
// solver): Ipopt plans nearly every update, and no primary solve runs past mpc_budget on the model clock.
TEST(ClosedLoop, AtOnePointTwoMetresPerSecondIpoptPlansNearlyEveryUpdateWithinItsBudget) {
  WalkConfig config = custom({{0.0, 0.0, 0.0, 0.0}, {3.0, 1.2, 0.0, 0.0}, {8.0, 1.2, 0.0, 0.0}, {10.0, 0.0, 0.0, 0.0}});
  config.controller.solver = wbc::Solver::Ipopt;
  const WalkSummary s = walk(config, "fast-ipopt");
  EXPECT_FALSE(s.fell) << s.dampingReason;
  // measured 3 of 550 (each a warm solve stopped at its 20-iteration budget with the elastic
  // kinematic rows active; the DDP plan stood in); 8 with a 15 ms warm deadline
  EXPECT_LE(s.stats.primaryFailures, s.stats.mpcUpdates / 50);
  std::ifstream log(runFolder("fast-ipopt") + "/mpc.csv");
  std::string line;
  std::getline(log, line);
  ASSERT_EQ(line.rfind("t,available_t,source,primary_status,primary_ok,late,injected,iterations,primary_model_s,", 0), 0u);
  int rows = 0;
  double longest = 0.0;
  while (std::getline(log, line)) {
    std::stringstream cells(line);
    std::string cell;
    for (int c = 0; c <= 8; ++c) std::getline(cells, cell, ',');
    longest = std::max(longest, std::stod(cell));
    ++rows;
  }
  EXPECT_EQ(rows, s.stats.mpcUpdates);
  EXPECT_LE(longest, config.controller.mpcBudget);
  std::printf("1.2 m/s with Ipopt: %d of %d updates without an Ipopt plan; longest modelled primary solve %.4f s\n",
              s.stats.primaryFailures, s.stats.mpcUpdates, longest);
}

// A simulated run depends on its config and seeds only: solve times come from the declared
// time_model, so two runs at once (each loading the machine for the other) write the same bytes.
TEST(Determinism, TwoRunsOfTheSameWalkAtOnceWriteIdenticalTimeSeries) {
  for (const char* mode : {"sync", "thread"}) {
    WalkConfig config;
    config.timeScale = 0.4;
    config.controller.solver = wbc::Solver::Ipopt;
    config.controller.mpcMode = robot::config::fromName<wbc::MpcMode>(mode, "mpc_mode");
    config.controller.faults = {0.1, wbc::FaultMode::Fail, 3};
    std::vector<WalkSummary> s(2);
    std::vector<std::thread> runs;
    for (int i = 0; i < 2; ++i) {
      runs.emplace_back([&, i] { s[i] = walk(config, std::string("determinism-") + mode + std::to_string(i)); });
    }
    for (auto& r : runs) r.join();
    const std::string a = readText(runFolder(std::string("determinism-") + mode + "0") + "/timeseries.csv");
    const std::string b = readText(runFolder(std::string("determinism-") + mode + "1") + "/timeseries.csv");
    EXPECT_GT(a.size(), 1000000u) << mode;
    EXPECT_TRUE(a == b) << mode << ": the two time series differ";
    EXPECT_FALSE(s[0].fell) << mode;
    EXPECT_EQ(s[0].stats.primaryFailures, s[1].stats.primaryFailures) << mode;
    EXPECT_GT(s[0].stats.ddpFallbacks, 0) << mode;
  }
}

TEST(Determinism, ThreadModeTakesUpEachPlanWhenItsModelledComputeTimeHasPassed) {
  WalkConfig config;
  config.scenario = "stand";
  config.duration = 1.0;
  config.controller.solver = wbc::Solver::Ipopt;
  config.controller.mpcMode = wbc::MpcMode::Thread;
  walk(config, "thread-delay");
  const auto rows = readCsv(runFolder("thread-delay") + "/mpc.csv");
  ASSERT_GT(rows.size(), 40u);
  ASSERT_EQ(rows[0][1], "available_t");
  for (std::size_t i = 2; i < rows.size(); ++i) {  // (the first plan is waited for)
    const double t = std::stod(rows[i][0]), available = std::stod(rows[i][1]);
    const double busy = std::stod(rows[i][8]) + std::stod(rows[i][9]);  // primary + backup, modelled
    EXPECT_NEAR(available - t, std::max(0.001, std::ceil(busy / 0.001 - 1e-9) * 0.001), 1.5e-3) << i;
  }
}

// Continuous turning, either way, in place and while walking: the heading passes ±π several times.
class Turning : public ::testing::TestWithParam<std::tuple<double, double, std::string>> {};

TEST_P(Turning, SeveralFullRevolutionsWithoutFalling) {
  const auto& [vx, wz, solver] = GetParam();
  const double revolutions = solver == "ipopt" ? 2.0 : 3.0;
  const double end = 1.0 + revolutions * 2.0 * M_PI / std::abs(wz) + 0.5;
  WalkConfig config = custom({{0, 0, 0, 0}, {1, vx, 0, wz}, {end, vx, 0, wz}});
  config.controller.solver = robot::config::fromName<wbc::Solver>(solver, "solver");
  const std::string name = "turn-" + std::to_string(vx) + "-" + std::to_string(wz) + "-" + solver;
  const WalkSummary s = walk(config, name);
  EXPECT_FALSE(s.fell) << s.dampingReason;
  EXPECT_LT(s.peakFeedForward, 8.0);
  EXPECT_TRUE(s.tracking[2].commanded);
  EXPECT_LT(s.tracking[2].rmsHold, 0.15 * std::abs(wz));
  // the heading turned through the revolutions (unwrapped from the time series' yaw in (−π, π])
  const auto rows = readCsv(runFolder(name) + "/timeseries.csv");
  const auto yawColumn = std::find(rows[0].begin(), rows[0].end(), "yaw") - rows[0].begin();
  double turned = 0.0, previous = std::stod(rows[1][yawColumn]);
  for (std::size_t i = 2; i < rows.size(); ++i) {
    const double yaw = std::stod(rows[i][yawColumn]);
    turned += std::remainder(yaw - previous, 2.0 * M_PI);
    previous = yaw;
  }
  EXPECT_GT(turned * std::copysign(1.0, wz) / (2.0 * M_PI), 0.9 * revolutions) << turned;
}

INSTANTIATE_TEST_SUITE_P(ClosedLoop, Turning,
                         ::testing::Values(std::tuple{0.0, 1.0, "ddp"}, std::tuple{0.0, -1.0, "ddp"},
                                           std::tuple{0.3, 0.8, "ddp"}, std::tuple{0.3, -0.8, "ddp"},
                                           std::tuple{0.3, -0.8, "ipopt"}),
                         [](const auto& p) {
                           std::string n = std::string(std::get<0>(p.param) > 0 ? "walking" : "in_place") +
                                           (std::get<1>(p.param) > 0 ? "_left_" : "_right_") + std::get<2>(p.param);
                           return n;
                         });

// Every cell of every file a run writes is defined: a finite number, a known word, or an empty cell
// where the docs say so (MPC and WBC columns outside walking, feet in damping).
TEST(ClosedLoop, EveryCellOfEveryOutputIsDefined) {
  WalkConfig walking;
  walking.timeScale = 0.2;
  walking.duration = 1.5;
  walking.controller.solver = wbc::Solver::Ipopt;
  walk(walking, "cells-walk");
  WalkConfig lost;  // ends in damping: every plan lost, no fallback
  lost.scenario = "stand";
  lost.duration = 1.0;
  lost.controller.solver = wbc::Solver::Ipopt;
  lost.controller.fallback = false;
  lost.controller.faults = {1.0, wbc::FaultMode::Fail, 1};
  walk(lost, "cells-damping");
  for (const char* name : {"cells-walk", "cells-damping"}) {
    const std::string dir = runFolder(name);
    const auto series = readCsv(dir + "/timeseries.csv");
    ASSERT_GT(series.size(), 2u);
    const auto& header = series[0];
    int emptyCells = 0;
    for (std::size_t i = 1; i < series.size(); ++i) {
      ASSERT_EQ(series[i].size(), header.size()) << name << " row " << i;
      const std::string& mode = series[i][2];
      ASSERT_TRUE(mode == "hold" || mode == "walk" || mode == "damping") << mode;
      for (std::size_t c = 0; c < header.size(); ++c) {
        const std::string& h = header[c];
        const std::string& cell = series[i][c];
        if (h == "mode") continue;
        if (h == "qp") {
          EXPECT_TRUE(mode == "walk" ? cell == "optimal" : cell.empty()) << name << " row " << i << ": " << cell;
          continue;
        }
        if (cell.empty()) {
          const bool mpcOrWbc = h.rfind("f_mpc_", 0) == 0 || h.rfind("f_wbc_", 0) == 0 || h.rfind("f_comp_", 0) == 0;
          const bool feet = h.rfind("foot_", 0) == 0;
          EXPECT_TRUE((mpcOrWbc && mode != "walk") || (feet && mode == "damping")) << name << " row " << i << " " << h;
          ++emptyCells;
          continue;
        }
        std::size_t used = 0;
        const double x = std::stod(cell, &used);
        EXPECT_EQ(used, cell.size()) << h << " = " << cell;
        EXPECT_TRUE(std::isfinite(x)) << name << " row " << i << " " << h << " = " << cell;
        EXPECT_LT(std::abs(x), 1e4) << name << " row " << i << " " << h << " = " << cell;  // (garbage looked like 4.8e180)
      }
    }
    EXPECT_GT(emptyCells, 0);
    const auto mpc = readCsv(dir + "/mpc.csv");
    for (std::size_t i = 1; i < mpc.size(); ++i) {
      ASSERT_EQ(mpc[i].size(), mpc[0].size());
      for (std::size_t c = 0; c < mpc[0].size(); ++c) {
        if (mpc[0][c] == "source" || mpc[0][c] == "primary_status" || mpc[0][c] == "primary_start") {
          EXPECT_FALSE(mpc[i][c].empty());
        } else {
          EXPECT_TRUE(std::isfinite(std::stod(mpc[i][c]))) << mpc[0][c] << " = " << mpc[i][c];
        }
      }
    }
    for (const char* file : {"summary.json", "metadata.json", "config.yaml", "velocities.svg", "top_view.svg"}) {
      std::string text = readText(dir + "/" + file);
      EXPECT_FALSE(text.empty()) << file;
      for (char& ch : text) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
      EXPECT_EQ(text.find("nan"), std::string::npos) << name << "/" << file;
      EXPECT_EQ(text.find("inf"), std::string::npos) << name << "/" << file;
    }
  }
}

TEST(Summary, ALateralScenarioReportsItsLateralTracking) {
  WalkConfig config = custom({{0, 0, 0, 0}, {1, 0, 0.3, 0}, {3, 0, 0.3, 0}, {4, 0, 0, 0}});
  const WalkSummary s = walk(config, "lateral");
  EXPECT_FALSE(s.fell);
  EXPECT_EQ(s.commanded, "v_y up to +0.30 m/s");
  EXPECT_FALSE(s.tracking[0].commanded);
  ASSERT_TRUE(s.tracking[1].commanded);
  EXPECT_DOUBLE_EQ(s.tracking[1].peak, 0.3);
  EXPECT_DOUBLE_EQ(s.tracking[1].holdStart, 1.0);  // the run's hold phase is the lateral one
  EXPECT_DOUBLE_EQ(s.tracking[1].holdEnd, 3.0);
  EXPECT_DOUBLE_EQ(s.holdStart, 1.0);
  EXPECT_DOUBLE_EQ(s.rmsLateral, s.tracking[1].rmsHold);
  EXPECT_GT(s.tracking[1].rmsHold, 0.0);
  EXPECT_LT(s.tracking[1].rmsHold, 0.1);
  const std::string summary = readText(runFolder("lateral") + "/summary.json");
  EXPECT_NE(summary.find("\"commanded\": \"v_y up to +0.30 m/s\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"vy\": {\"commanded\": true, \"peak\": 0.3000, \"hold_phase_s\": [1.000, 3.000]"),
            std::string::npos) << summary;
}

TEST(Gaits, EveryOfferedGaitWalksItsScenario) {
  WalkConfig walkGait;
  walkGait.controller.gait = ocp::GaitType::Walk;
  const WalkSummary s = walk(walkGait, "gait-walk");
  EXPECT_FALSE(s.fell) << s.dampingReason;
  EXPECT_LT(s.rmsForward, 0.1);
  WalkConfig standing;
  standing.scenario = "stand";
  standing.duration = 2.0;
  standing.controller.gait = ocp::GaitType::Static;
  EXPECT_FALSE(walk(standing, "gait-static").fell);
  // static keeps every foot down: refused for a moving reference, before anything runs
  WalkConfig moving;
  moving.controller.gait = ocp::GaitType::Static;
  try {
    moving.validate();
    FAIL() << "static gait on the forward scenario was accepted";
  } catch (const robot::config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("standing only"), std::string::npos) << e.what();
  }
  EXPECT_THROW(robot::config::parse<WalkConfig>("controller: {gait: pace}\n"), robot::config::ConfigError);
}

TEST(WalkConfig, AMapInAUserConfigMergesIntoTheDefaults) {
  const auto c = robot::config::parse<WalkConfig>("controller: {ipopt: {options: {print_level: 3, tol: ~}}}\n");
  const auto& options = c.controller.ipopt.options;
  EXPECT_EQ(options.at("print_level"), "3");
  EXPECT_EQ(options.count("tol"), 0u);  // a null value removes a default
  EXPECT_EQ(options.at("linear_solver"), "ldlt");  // the other defaults stay
  EXPECT_EQ(options.size(), ocp::IpoptSettings{}.options.size() - 1);
  EXPECT_NE(robot::config::toYaml(c).find("linear_solver: ldlt"), std::string::npos);  // the resolved config shows it
}

TEST(WalkConfig, NonFiniteAndOutOfRangeNumbersAreRefusedNamingTheKey) {
  auto error = [](const std::string& yaml) {
    try {
      robot::config::parse<WalkConfig>(yaml, "walk.yaml");
    } catch (const robot::config::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const std::string knots = "scenario: custom\nknots:\n  - {t: 0, vx: 0}\n  - {t: 1, vx: .nan}\n";
  EXPECT_NE(error(knots).find("key 'knots[1].vx' = .nan: must be a finite number"), std::string::npos) << error(knots);
  const std::string unsorted = "scenario: custom\nknots:\n  - {t: 0}\n  - {t: 2}\n  - {t: 1}\n";
  EXPECT_NE(error(unsorted).find("key 'knots[2].t' = 1"), std::string::npos) << error(unsorted);
  EXPECT_NE(error("controller: {mpc_budget: .inf}\n").find("controller.mpc_budget"), std::string::npos);
  EXPECT_NE(error("duration: 1e9\n").find("'duration'"), std::string::npos);
  EXPECT_NE(error("controller: {swing_apex: 1e308}\n").find("controller.swing_apex"), std::string::npos);
  EXPECT_NE(error("controller: {timing: sundial}\n").find("controller.timing"), std::string::npos);
  // the forms of the paper's scheme are named choices
  EXPECT_NE(error("controller: {mpc_state: trunk}\n").find("mpc_state' = trunk: must be 'base' or 'com'"),
            std::string::npos) << error("controller: {mpc_state: trunk}\n");
  EXPECT_NE(error("controller: {wbc: {ik: stacked}}\n").find("ik' = stacked"), std::string::npos);
  EXPECT_NE(error("controller: {ocp: {heuristic: raibert}}\n").find("heuristic' = raibert"), std::string::npos);
}

// The kinematic limit measured on Bullet's feet (the OCP's expression on the truth): at 1 m/s with the
// limit tightened to 0.205 m, the DDP's penalty lets the real feet exceed it about three times as far as
// Ipopt's hard limit does (0.021 against 0.0067 m² in the earlier binding-kinematic sweep); at the default limit
// the two are close.
TEST(ClosedLoop, TheKinematicLimitIsMeasuredOnBulletsFeetAndTheHardLimitHoldsThemCloser) {
  WalkConfig config = custom({{0.0, 0.0, 0.0, 0.0}, {2.0, 1.0, 0.0, 0.0}, {5.0, 1.0, 0.0, 0.0}, {7.0, 0.0, 0.0, 0.0}});
  config.controller.ocp.kinematicLimit = 0.205;
  config.controller.solver = wbc::Solver::Ddp;
  const WalkSummary penalty = walk(config, "tight-kinematic-ddp");
  config.controller.solver = wbc::Solver::Ipopt;
  const WalkSummary hard = walk(config, "tight-kinematic-ipopt");
  ASSERT_FALSE(penalty.fell || hard.fell);
  std::printf("applied kinematic violation at d_lim 0.205 m: DDP %.4f, Ipopt %.4f m² (planned %.4f, %.4f)\n",
              penalty.kinematicViolation, hard.kinematicViolation, penalty.plannedKinematicViolation,
              hard.plannedKinematicViolation);
  EXPECT_GT(penalty.kinematicViolation, 0.01);
  EXPECT_LT(hard.kinematicViolation, 0.5 * penalty.kinematicViolation);
  EXPECT_LT(hard.plannedKinematicViolation, 1e-4);
  EXPECT_GT(penalty.plannedKinematicViolation, 0.01);
}
