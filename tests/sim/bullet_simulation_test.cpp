#include "sim/bullet_simulation.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "robot/robot.hpp"

using namespace robot;
using sim::BulletSimulation;
using sim::SimConfig;

namespace {

class BulletTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { model_ = new Model(solo12::loadModel()); }
  static void TearDownTestSuite() { delete model_; }
  static const Model& model() { return *model_; }
  static inline Model* model_ = nullptr;
};

// Joint PD at q* plus the static feed-forward that carries the weight through the four feet.
JointCommand standingCommand(const Model& model, const JointVector& qj, double kp = 3.0, double kd = 0.3) {
  JointCommand cmd;
  cmd.q = qj;
  cmd.tau = solo12::standingTorques(model, qj);
  cmd.kp.setConstant(kp);
  cmd.kd.setConstant(kd);
  return cmd;
}

double totalEnergy(const Model& model, Data& data, const ConfigVector& q, const TangentVector& v) {
  const Eigen::MatrixXd M = crba(model, data, q);
  const Vector3 com = centerOfMass(model, data, q);
  return 0.5 * v.dot(M * v) - model.mass * model.gravity.dot(com);
}

TEST_F(BulletTest, StateRoundTripsThroughBullet) {
  BulletSimulation simulation(model(), SimConfig{});
  const ConfigVector q = randomConfiguration(model(), 3);
  std::srand(4);
  const TangentVector v = TangentVector::Random(18);
  simulation.setState(q, v);
  const auto& truth = simulation.groundTruth();
  EXPECT_TRUE(truth.q.head<3>().isApprox(q.head<3>(), 1e-12));
  EXPECT_TRUE(basePlacement(truth.q).R.isApprox(basePlacement(q).R, 1e-12));
  EXPECT_TRUE(truth.q.tail<12>().isApprox(q.tail<12>(), 1e-12));
  EXPECT_TRUE(truth.v.isApprox(v, 1e-12));
}

TEST_F(BulletTest, BulletForwardDynamicsEqualsOurs) {
  // The independent check of robot::: Bullet's articulated-body algorithm against M⁻¹(τ − b).
  BulletSimulation simulation(model(), SimConfig{});
  Data data(model());
  double worst = 0.0;
  for (unsigned seed = 0; seed < 20; ++seed) {
    const ConfigVector q = randomConfiguration(model(), seed);
    std::srand(seed + 1000);
    const TangentVector v = TangentVector::Random(18) * 2.0;
    const JointVector tau = JointVector::Random() * 2.5;
    TangentVector tauFull = TangentVector::Zero(18);
    tauFull.tail<12>() = tau;
    const TangentVector ours = forwardDynamics(model(), data, q, v, tauFull);
    const TangentVector bullet = simulation.forwardDynamics(q, v, tau);
    const double err = (ours - bullet).norm() / (1.0 + ours.norm());
    worst = std::max(worst, err);
    EXPECT_LT(err, 1e-8) << "seed " << seed << "\nours   " << ours.transpose() << "\nbullet " << bullet.transpose();
  }
  std::printf("worst relative difference, robot:: vs Bullet forward dynamics: %.2e\n", worst);
}

TEST_F(BulletTest, StandsStillForTenSecondsOnPdAndStaticFeedForward) {
  BulletSimulation simulation(model(), SimConfig{});
  const JointCommand cmd = standingCommand(model(), solo12::qInit());
  const double dt = simulation.controlPeriod();
  double zmin = 1e9, zmax = -1e9, vsq = 0.0;
  int samples = 0;
  Vector3 start = Vector3::Zero();
  for (int k = 0; k < static_cast<int>(10.0 / dt); ++k) {
    simulation.send(cmd);
    const auto& truth = simulation.groundTruth();
    if (k == static_cast<int>(1.0 / dt)) start = truth.q.head<3>();  // after the initial settling
    if (k >= static_cast<int>(1.0 / dt)) {
      zmin = std::min(zmin, truth.q[2]);
      zmax = std::max(zmax, truth.q[2]);
      vsq += truth.v.tail<12>().squaredNorm() / 12.0;
      ++samples;
    }
  }
  const auto& truth = simulation.groundTruth();
  const double drift = (truth.q.head<2>() - start.head<2>()).norm();
  const double jointRms = std::sqrt(vsq / samples);
  std::printf("standing 10 s: base height %.4f m, range %.2e m, drift %.2e m, joint speed RMS %.2e rad/s\n",
              truth.q[2], zmax - zmin, drift, jointRms);
  // measured: range 2.7e-8 m, drift 5.2e-7 m, joint speed 1.7e-7 rad/s (deterministic); a sinking or
  // creeping robot (a wrong feed-forward, a contact that slides) breaks these by orders of magnitude
  EXPECT_LT(zmax - zmin, 1e-6);
  EXPECT_LT(drift, 1e-5);
  EXPECT_LT(jointRms, 1e-5);
  // the base stays at the standing height (the PD error is small with the feed-forward)
  EXPECT_NEAR(truth.q[2], solo12::standingConfiguration(model(), solo12::qInit())[2], 1e-2);
}

TEST_F(BulletTest, ContactForcesCarryTheWeightAndASteadyPush) {
  SimConfig config;
  config.pushes.push_back({1.0, 2.0, Vector3(0.0, 3.0, 0.0), Vector3::Zero()});
  BulletSimulation simulation(model(), config);
  const JointCommand cmd = standingCommand(model(), solo12::qInit(), 6.0, 0.3);
  auto total = [&] {
    Vector3 sum = Vector3::Zero();
    for (const Vector3& f : simulation.groundTruth().footForces) sum += f;
    return sum;
  };
  Vector3 sumStanding = Vector3::Zero(), sumPushed = Vector3::Zero();
  for (int k = 0; k < 2500; ++k) {
    simulation.send(cmd);
    if (k >= 500 && k < 1000) sumStanding += total() / 500.0;
    if (k >= 2000) sumPushed += total() / 500.0;
  }
  const double weight = model().mass * 9.81;
  std::printf("contact forces standing (%.3f %.3f %.3f) N, pushed (%.3f %.3f %.3f) N, weight %.3f N\n", sumStanding.x(),
              sumStanding.y(), sumStanding.z(), sumPushed.x(), sumPushed.y(), sumPushed.z(), weight);
  EXPECT_NEAR(sumStanding.z(), weight, 0.01 * weight);
  EXPECT_NEAR(sumStanding.head<2>().norm(), 0.0, 0.05);
  EXPECT_NEAR(sumPushed.y(), -3.0, 0.15);  // friction holds the push
  for (bool c : simulation.groundTruth().footContact) EXPECT_TRUE(c);
}

TEST_F(BulletTest, AnUnmodelledPayloadWeighsOnTheFeet) {
  SimConfig config;
  config.payloadMass = 0.1;
  config.payloadPosition = Vector3(0.05, 0.0, 0.02);
  BulletSimulation simulation(model(), config);
  const JointCommand cmd = standingCommand(model(), solo12::qInit(), 6.0, 0.3);
  double fz = 0.0;
  for (int k = 0; k < 1000; ++k) {
    simulation.send(cmd);
    if (k >= 500) {
      for (const Vector3& f : simulation.groundTruth().footForces) fz += f.z() / 500.0;
    }
  }
  EXPECT_NEAR(fz, (model().mass + 0.1) * 9.81, 0.01 * model().mass * 9.81);
  // the model-side state is unchanged: the base pose still reads back through the payload-shifted frame
  EXPECT_NEAR(simulation.groundTruth().q.segment<4>(3).norm(), 1.0, 1e-9);
  EXPECT_LT(simulation.groundTruth().v.head<6>().norm(), 1e-3);
}

TEST_F(BulletTest, DropFromFiveCentimetresSettlesAndTorquesStaySaturated) {
  SimConfig config;
  config.initialHeight = 0.05;
  BulletSimulation simulation(model(), config);
  const JointCommand cmd = standingCommand(model(), solo12::qInit(), 20.0, 0.5);  // stiff: saturates on impact
  double peak = 0.0;
  for (int k = 0; k < 3000; ++k) {
    simulation.send(cmd);
    peak = std::max(peak, simulation.groundTruth().torques.cwiseAbs().maxCoeff());
  }
  const auto& truth = simulation.groundTruth();
  std::printf("drop 5 cm: peak |torque| %.4f N·m, final base speed %.2e m/s, height %.4f m\n", peak,
              truth.v.head<3>().norm(), truth.q[2]);
  EXPECT_LE(peak, 2.5 + 1e-12);
  EXPECT_NEAR(peak, 2.5, 1e-9);  // the impact does saturate
  EXPECT_LT(truth.v.head<3>().norm(), 1e-2);
  EXPECT_GT(truth.q[2], 0.15);
}

TEST_F(BulletTest, EnergyIsConservedWithoutDampingOrContact) {
  SimConfig config;
  config.initialHeight = 20.0;  // no ground contact within the test
  BulletSimulation simulation(model(), config);
  Data data(model());
  ConfigVector q = simulation.groundTruth().q;
  q.tail<12>() = solo12::qInit();
  std::srand(7);
  TangentVector v = TangentVector::Random(18) * 0.5;
  simulation.setState(q, v);
  const double e0 = totalEnergy(model(), data, q, v);
  double worst = 0.0, exchanged = 0.0;
  for (int k = 0; k < 500; ++k) {
    simulation.send(JointCommand{});  // no torque at all
    const auto& t = simulation.groundTruth();
    worst = std::max(worst, std::abs(totalEnergy(model(), data, t.q, t.v) - e0));
    exchanged = std::max(exchanged, 0.5 * t.v.dot(crba(model(), data, t.q) * t.v));
  }
  std::printf("free flight 0.5 s at 1 kHz: worst energy error %.3e J, largest kinetic energy %.3f J\n", worst,
              exchanged);
  // Bullet's semi-implicit Euler is first order: stated tolerance 1 % of the kinetic energy exchanged.
  EXPECT_LT(worst, 1e-2 * exchanged);
}

TEST_F(BulletTest, AnImpulseChangesTheMomentumByItself) {
  // Exact in continuous time; Bullet's semi-implicit Euler evaluates the momentum at the next pose, an
  // O(dt) error (the impulse sets the limbs moving at ~4 rad/s): it must shrink with the physics step.
  auto momentumError = [&](int substeps) {
    SimConfig config;
    config.gravity.setZero();
    config.initialHeight = 1.0;
    config.substeps = substeps;
    config.pushes.push_back({0.01, 0.0, Vector3::Zero(), Vector3(0.0, 0.5, 0.0)});
    BulletSimulation simulation(model(), config);
    Data data(model());
    for (int k = 0; k < 12; ++k) simulation.send(JointCommand{});  // the impulse at 10 ms, then 1 ms more
    const auto& t = simulation.groundTruth();
    const Vector3 comVelocity = jacobianCenterOfMass(model(), data, t.q) * t.v;
    return (comVelocity - Vector3(0.0, 0.5 / model().mass, 0.0)).norm() / (0.5 / model().mass);
  };
  const double coarse = momentumError(1), fine = momentumError(10);
  std::printf("impulse 0.5 N·s: relative momentum error %.2e (1 ms steps), %.2e (0.1 ms steps)\n", coarse, fine);
  EXPECT_LT(coarse, 1e-3);
  EXPECT_LT(fine, 0.2 * coarse);  // first-order convergence
}

TEST_F(BulletTest, JointLimitsHold) {
  // The robot in the air, a knee driven hard towards its limit of 2.6 rad at full torque.
  SimConfig config;
  config.initialHeight = 5.0;
  config.gravity.setZero();
  BulletSimulation simulation(model(), config);
  JointCommand cmd;
  cmd.tau[2] = 2.5;    // FL_KFE, positive
  cmd.tau[4] = -2.5;   // FR_HFE, towards its lower limit of -1.3 rad
  double maxKnee = -1e9, minHip = 1e9;
  for (int k = 0; k < 1000; ++k) {
    simulation.send(cmd);
    maxKnee = std::max(maxKnee, simulation.groundTruth().q[7 + 2]);
    minHip = std::min(minHip, simulation.groundTruth().q[7 + 4]);
  }
  std::printf("joint limits: FL_KFE max %.4f final %.4f (limit 2.6), FR_HFE min %.4f final %.4f (limit -1.3)\n", maxKnee,
              simulation.groundTruth().q[9], minHip, simulation.groundTruth().q[11]);
  // Bullet's limits are soft (a velocity constraint with error reduction, active once violated): under
  // the full motor torque a joint settles slightly past its limit. Stated tolerance: 0.1 rad.
  EXPECT_GT(maxKnee, 2.6);
  EXPECT_LT(maxKnee, 2.6 + 0.1);
  EXPECT_LT(minHip, -1.3);
  EXPECT_GT(minHip, -1.3 - 0.1);
  EXPECT_LT(std::abs(simulation.groundTruth().v[6 + 2]) + std::abs(simulation.groundTruth().v[6 + 4]), 1e-3);  // held
}

TEST_F(BulletTest, ImuReadsGravityAtRest) {
  BulletSimulation simulation(model(), SimConfig{});
  const JointCommand cmd = standingCommand(model(), solo12::qInit());
  for (int k = 0; k < 1000; ++k) simulation.send(cmd);
  const SensorData& s = simulation.read();
  const Matrix3 R = s.imuOrientation.toRotationMatrix();
  EXPECT_TRUE(s.accelerometer.isApprox(R.transpose() * Vector3(0, 0, 9.81), 1e-3)) << s.accelerometer.transpose();
  EXPECT_LT(s.gyro.norm(), 1e-3);
  EXPECT_NEAR(s.time, 1.0, 1e-9);
  EXPECT_TRUE(s.q.isApprox(simulation.groundTruth().q.tail<12>(), 1e-14));
}

TEST_F(BulletTest, SensorNoiseAndBiasFromTheConfig) {
  SimConfig config;
  config.noise.jointPosition = 1e-3;
  config.noise.gyroBias = Vector3(0.01, 0.0, 0.0);
  BulletSimulation simulation(model(), config);
  const JointCommand cmd = standingCommand(model(), solo12::qInit());
  double sq = 0.0, gx = 0.0;
  const int n = 2000;
  for (int k = 0; k < n; ++k) {
    simulation.send(cmd);
    sq += (simulation.read().q - simulation.groundTruth().q.tail<12>()).squaredNorm() / 12.0;
    gx += simulation.read().gyro.x() - simulation.groundTruth().v[3];
  }
  EXPECT_NEAR(std::sqrt(sq / n), 1e-3, 1e-4);
  EXPECT_NEAR(gx / n, 0.01, 1e-9);
}

TEST_F(BulletTest, PhysicsSubstepsRunThePdAtEveryStep) {
  SimConfig config;
  config.substeps = 4;
  BulletSimulation simulation(model(), config);
  const JointCommand cmd = standingCommand(model(), solo12::qInit());
  for (int k = 0; k < 2000; ++k) simulation.send(cmd);
  EXPECT_NEAR(simulation.time(), 2.0, 1e-9);
  EXPECT_NEAR(simulation.groundTruth().q[2], solo12::standingConfiguration(model(), solo12::qInit())[2], 1e-2);
}

TEST_F(BulletTest, BadCommandsAndConfigsAreRefusedWithTheirName) {
  BulletSimulation simulation(model(), SimConfig{});
  JointCommand cmd;
  cmd.tau[4] = std::numeric_limits<double>::quiet_NaN();
  try {
    simulation.send(cmd);
    FAIL() << "a NaN command was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("tau[4]"), std::string::npos) << e.what();
  }
  EXPECT_DOUBLE_EQ(simulation.time(), 0.0);  // nothing was simulated

  auto configError = [](const std::string& yaml) {
    try {
      config::parse<SimConfig>(yaml, "sim.yaml");
    } catch (const config::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(configError("ground: {lateral_friction: -0.5}").find("ground.lateral_friction"), std::string::npos);
  EXPECT_NE(configError("ground: {lateral_friction: -0.5}").find("sim.yaml"), std::string::npos);
  const std::string unknown = configError("substep: 4");
  EXPECT_NE(unknown.find("unknown key 'substep'"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("substeps"), std::string::npos) << unknown;  // lists the known keys
  EXPECT_NE(configError("noise: {gyro_std: abc}").find("noise.gyro_std"), std::string::npos);
  EXPECT_NE(configError("initial_joints: [0, 1]").find("expected 12 numbers"), std::string::npos);
  EXPECT_NE(configError("pushes: [{time: 1, duration: 0, force: [1, 0, 0]}]").find("pushes"), std::string::npos);
}

}  // namespace
