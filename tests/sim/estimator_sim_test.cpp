// The estimator against the ground truth of a simulated motion: the base sways forward/back and up/down
// on four fixed feet (every leg moves alike, so the base translates without slipping).
#include <gtest/gtest.h>

#include <cmath>

#include "robot/robot.hpp"
#include "sim/bullet_simulation.hpp"

using namespace robot;

TEST(EstimatorInSimulation, VelocityMatchesTheTruthOfASwayingBase) {
  const Model model = solo12::loadModel();
  sim::SimConfig config;
  config.noise.jointVelocity = 0.02;  // realistic encoder-rate noise
  config.noise.accelerometer = 0.05;
  config.noise.gyro = 0.002;
  sim::BulletSimulation simulation(model, config);
  Estimator estimator(model, EstimatorConfig{});
  const std::array<bool, 4> stance{true, true, true, true};
  estimator.reset(simulation.read(), stance);

  double errSq = 0.0, truthSq = 0.0;
  int n = 0;
  const double dt = simulation.controlPeriod();
  for (int k = 0; k < 4000; ++k) {
    const double t = k * dt, f = 1.0;
    JointCommand cmd;
    const double s = std::sin(2 * M_PI * f * t), c = std::cos(2 * M_PI * f * t);
    for (int leg = 0; leg < 4; ++leg) {
      cmd.q.segment<3>(3 * leg) << 0.0, 0.9 + 0.08 * s, -1.64 + 0.1 * s;
      cmd.v.segment<3>(3 * leg) << 0.0, 0.08 * 2 * M_PI * f * c, 0.1 * 2 * M_PI * f * c;
    }
    cmd.tau = solo12::standingTorques(model, cmd.q);
    cmd.kp.setConstant(10.0);
    cmd.kd.setConstant(0.3);
    simulation.send(cmd);
    const BaseEstimate& e = estimator.update(simulation.read(), stance);
    for (bool touching : simulation.groundTruth().footContact) ASSERT_TRUE(touching) << "a foot lifted at t = " << t;
    if (t > 1.0) {
      const Vector3 truth = simulation.groundTruth().v.head<3>();
      errSq += (e.linearVelocity - truth).squaredNorm();
      truthSq += truth.squaredNorm();
      ++n;
    }
  }
  const double rms = std::sqrt(errSq / n), motion = std::sqrt(truthSq / n);
  std::printf("estimated base velocity: RMS error %.4f m/s for an RMS motion of %.4f m/s\n", rms, motion);
  EXPECT_GT(motion, 0.05);  // the base did move
  EXPECT_LT(rms, 0.005);    // stated accuracy: 5 mm/s RMS with noisy sensors
}
