// The DDP MPCs in closed loop on the SUNDIALS centroidal plant (no WBC): the forward scenario.
#include "ocp/mpc.hpp"

#include <gtest/gtest.h>

#include "sim/centroidal_plant.hpp"
#include "support/ocp_fixture.hpp"

using namespace ocp;

namespace {

struct ClosedLoopStats {
  double holdRms = 0.0;        // forward velocity error, hold phase 4–6 s
  double maxTilt = 0.0;        // roll, pitch
  double heightError = 0.0;    // max |z − h|
  double predictionRms = 0.0;  // ‖x̂₁ − x(t + Δt)‖ over the run (the MPC model against the true centroidal motion)
  int failures = 0;
  int updates = 0;
  double maxIterations = 0;
};

ClosedLoopStats runForwardScenario(Variant variant) {
  const RobotConstants& rc = soloConstants();
  const CentroidalFormulation f(OcpConfig{}, rc, variant);
  DdpMpc mpc(f, DdpSettings{});
  GaitSchedule gait(GaitType::Trot);
  const VelocityProfile profile = VelocityProfile::named("forward");
  sim::CentroidalPlant plant(rc.mass, rc.inertia, Vector3(0, 0, -rc.gravity));
  const double h = soloComHeight(), dt = f.config().dt;
  sim::CentroidalPlant::State state;
  state.p = Vector3(0, 0, h);
  plant.reset(state);
  FootVectors feet = feetUnderShoulders(0, 0, 0, f.config().footholdHeight);
  MpcSolution previous;
  Contacts before = gait.at(0);
  ClosedLoopStats stats;
  double holdSq = 0.0, predSq = 0.0;
  int hold = 0;
  for (int k = 0; k * dt < profile.duration(); ++k) {
    const double t = k * dt;
    const auto& s = plant.state();
    // feet that touched down since the last update stand where the MPC planned them
    const Contacts now = gait.at(0);
    for (int i = 0; i < kFeet; ++i) {
      if (now[i] && !before[i] && !previous.footholds.empty()) feet[i] = previous.footholds[1][i];
    }
    before = now;
    MpcInput in;
    in.x0 << s.p, robot::rpyFromRotation(s.R), s.v, s.w;
    in.feet = feet;
    in.velocity = Vector3(s.v.x(), s.v.y(), 0.0);
    in.reference = profile.at(t);
    in.height = h;
    const MpcSolution& sol = mpc.update(in, gait);
    stats.failures += !sol.ok;
    stats.maxIterations = std::max<double>(stats.maxIterations, sol.iterations);
    sim::CentroidalPlant::Forces forces{}, points{};
    for (int i = 0; i < kFeet; ++i) forces[i] = sol.forces[i], points[i] = feet[i];
    plant.step(dt, forces, points);
    const auto& n = plant.state();
    Vector12 actual;
    actual << n.p, robot::rpyFromRotation(n.R), n.v, n.w;
    predSq += (actual - sol.states[1]).squaredNorm();
    const Vector3 rpy = robot::rpyFromRotation(n.R);
    stats.maxTilt = std::max({stats.maxTilt, std::abs(rpy.x()), std::abs(rpy.y())});
    stats.heightError = std::max(stats.heightError, std::abs(n.p.z() - h));
    if (t >= 4.0 && t < 6.0) {
      const double vForward = std::cos(rpy.z()) * n.v.x() + std::sin(rpy.z()) * n.v.y();
      holdSq += std::pow(vForward - profile.at(t + dt).vx, 2);
      ++hold;
    }
    previous = sol;
    gait.roll();
    ++stats.updates;
    if (!n.p.allFinite() || stats.heightError > 0.2) break;  // diverged: stop, the assertions report it
  }
  stats.holdRms = std::sqrt(holdSq / std::max(hold, 1));
  stats.predictionRms = std::sqrt(predSq / std::max(stats.updates, 1));
  return stats;
}

class RecedingHorizon : public ::testing::TestWithParam<Variant> {};

TEST_P(RecedingHorizon, TracksTheForwardScenarioOnTheCentroidalPlant) {
  const ClosedLoopStats s = runForwardScenario(GetParam());
  std::printf("%s on the CVODE plant: %d updates, hold-phase vx RMS %.4f m/s, max tilt %.4f rad, max |dz| %.4f m, "
              "prediction RMS %.2e, %d failed solves, at most %.0f iterations\n",
              variantName(GetParam()).c_str(), s.updates, s.holdRms, s.maxTilt, s.heightError, s.predictionRms,
              s.failures, s.maxIterations);
  EXPECT_GE(s.updates, 500);  // the whole 10 s scenario, far more than 100 updates
  EXPECT_EQ(s.failures, 0);
  EXPECT_LT(s.holdRms, 0.1);
  EXPECT_LT(s.maxTilt, 0.1);
  EXPECT_LT(s.heightError, 0.02);
}

INSTANTIATE_TEST_SUITE_P(Variants, RecedingHorizon,
                         ::testing::Values(Variant::Linear, Variant::Nonlinear, Variant::Footsteps),
                         [](const auto& param) { return variantName(param.param); });

}  // namespace
