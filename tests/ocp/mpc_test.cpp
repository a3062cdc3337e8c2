// The DDP MPCs in closed loop on the SUNDIALS centroidal plant (no WBC): the forward scenario.
#include "ocp/mpc.hpp"

#include <gtest/gtest.h>

#include "support/centroidal_loop.hpp"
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
  const CentroidalFormulation f(OcpConfig{}, soloConstants(), variant);
  DdpMpc mpc(f, DdpSettings{});
  const VelocityProfile profile = VelocityProfile::named("forward");
  const double h = soloComHeight(), dt = f.config().dt;
  ClosedLoopStats stats;
  double holdSq = 0.0, predSq = 0.0;
  int hold = 0;
  testing_support::runOnCentroidalPlant(
      mpc, f, soloConstants(), h, static_cast<int>(std::lround(profile.duration() / dt)),
      [&](int k) { return profile.at(k * dt); },
      [&](const testing_support::LoopStep& step) {
        const auto& n = step.after;
        const Vector3 rpy = robot::rpyFromRotation(n.R);
        Vector12 actual;
        actual << n.p, rpy, n.v, n.w;
        predSq += (actual - step.solution.states[1]).squaredNorm();
        stats.failures += !step.solution.ok;
        stats.maxIterations = std::max<double>(stats.maxIterations, step.solution.iterations);
        stats.maxTilt = std::max({stats.maxTilt, std::abs(rpy.x()), std::abs(rpy.y())});
        stats.heightError = std::max(stats.heightError, std::abs(n.p.z() - h));
        const double t = step.k * dt;
        if (t >= 4.0 && t < 6.0) {
          const double vForward = std::cos(rpy.z()) * n.v.x() + std::sin(rpy.z()) * n.v.y();
          holdSq += std::pow(vForward - profile.at(t + dt).vx, 2);
          ++hold;
        }
        ++stats.updates;
        return n.p.allFinite() && stats.heightError < 0.2;  // diverged: stop, the assertions report it
      });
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
