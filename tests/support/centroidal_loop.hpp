#pragma once
// An MPC in closed loop on the CVODE centroidal plant (no WBC): from rest with the feet under the
// shoulders, the gait rolling one node per update, each foot landing where the MPC planned it.
// Shared by the ocp tests and benchmarks.
#include <functional>

#include "ocp/mpc.hpp"
#include "robot/estimator.hpp"
#include "sim/centroidal_plant.hpp"

namespace testing_support {

struct LoopStep {
  int k;                             ///< update index (t = k Δt)
  const ocp::MpcInput& input;
  const ocp::MpcSolution& solution;
  const sim::CentroidalPlant::State& after;  ///< the plant Δt later
  const ocp::GaitSchedule& gait;             ///< the gait of the update
};

/// v* at update k rising by 0.04 m/s per update to 1 m/s and held: where the footstep MPC's kinematic
/// limit binds (al_ddp_test, BM_ConstraintHandling).
inline ocp::Twist2d rampToOneMetrePerSecond(int k) { return {std::min(1.0, 0.04 * k), 0.0, 0.0}; }

/// Runs `updates` MPC updates; `reference(k)` is v* at update k; `observe` sees every step and may
/// return false to stop early; `disturb` (optional) may change the plant before update k (a push).
inline void runOnCentroidalPlant(ocp::CentroidalMpc& mpc, const ocp::CentroidalFormulation& f,
                                 const ocp::RobotConstants& rc, double height, int updates,
                                 const std::function<ocp::Twist2d(int)>& reference,
                                 const std::function<bool(const LoopStep&)>& observe,
                                 const std::function<void(int, sim::CentroidalPlant&)>& disturb = {}) {
  using namespace ocp;
  sim::CentroidalPlant plant(rc.mass, rc.inertia, Vector3(0, 0, -rc.gravity));
  sim::CentroidalPlant::State s0;
  s0.p = Vector3(0, 0, height);
  plant.reset(s0);
  GaitSchedule gait(GaitType::Trot, 24);
  FootVectors feet = zeroFeet();
  for (int i = 0; i < kFeet; ++i) feet[i] = Vector3(rc.shoulders[i].x(), rc.shoulders[i].y(), f.config().footholdHeight);
  Contacts before = gait.at(0);
  std::vector<FootVectors> planned;
  for (int k = 0; k < updates; ++k) {
    const Contacts now = gait.at(0);
    for (int i = 0; i < kFeet; ++i) {
      if (now[i] && !before[i] && !planned.empty()) feet[i] = planned[1][i];
    }
    before = now;
    if (disturb) disturb(k, plant);
    const auto& s = plant.state();
    MpcInput in;
    in.x0 << s.p, robot::rpyFromRotation(s.R), s.v, s.w;
    for (int i = 0; i < kFeet; ++i) in.feet[i] = feet[i];
    in.velocity = Vector3(s.v.x(), s.v.y(), 0.0);
    in.reference = reference(k);
    in.height = height;
    const MpcSolution& sol = mpc.update(in, gait);
    planned = sol.footholds;
    sim::CentroidalPlant::Forces forces{}, points{};
    for (int i = 0; i < kFeet; ++i) forces[i] = sol.forces[i], points[i] = feet[i];
    plant.step(f.config().dt, forces, points);
    if (!observe({k, in, sol, plant.state(), gait})) break;
    gait.roll();
  }
}

}  // namespace testing_support
