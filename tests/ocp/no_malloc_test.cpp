// The MPC runs at 50 Hz inside the 1 kHz loop: after its first update (which sizes every buffer), an
// update allocates nothing. Built against ocp_nomalloc (EIGEN_RUNTIME_NO_MALLOC).
#include <gtest/gtest.h>

#include "ocp/mpc.hpp"
#include "support/allocation_guard.hpp"
#include "support/ocp_fixture.hpp"

using namespace ocp;

TEST(NoMalloc, MpcUpdatesDoNotAllocate) {
  for (Variant v : {Variant::Linear, Variant::Nonlinear, Variant::Footsteps}) {
    const CentroidalFormulation f(OcpConfig{}, soloConstants(), v);
    DdpMpc mpc(f, DdpSettings{});
    GaitSchedule gait(GaitType::Trot);
    MpcInput in;
    in.height = soloComHeight();
    in.x0[2] = in.height;
    in.feet = feetUnderShoulders(0, 0, 0, f.config().footholdHeight);
    in.reference = {0.3, 0.0, 0.1};
    mpc.update(in, gait);  // sizes the buffers
    long allocations = 0;
    int iterations = 0;
    for (int k = 0; k < 30; ++k) {
      gait.roll();
      in.x0[6] = 0.01 * k;
      testing_support::NoMallocScope guard;
      iterations += mpc.update(in, gait).iterations;
      allocations += guard.count();
    }
    EXPECT_EQ(allocations, 0) << variantName(v);
    EXPECT_GT(iterations, 0);  // the solver did work
  }
}

// The constrained DDP's updates, where the rows bind (accelerating to 1 m/s: the kinematic limit and
// the pyramid) and its multipliers, penalties and gains shift with the states.
// Both clocks: the wall clock's deadline checks included.
TEST(NoMalloc, ConstrainedDdpUpdatesDoNotAllocate) {
  for (auto [v, clock] : {std::pair{Variant::Linear, SolveClock::Model}, std::pair{Variant::Nonlinear, SolveClock::Model},
                          std::pair{Variant::Footsteps, SolveClock::Model}, std::pair{Variant::Footsteps, SolveClock::Wall}}) {
    const CentroidalFormulation f(OcpConfig{}, soloConstants(), v);
    DdpMpc mpc(f, DdpSettings{}, AlDdpSettings{}, clock);
    GaitSchedule gait(GaitType::Trot);
    MpcInput in;
    in.height = soloComHeight();
    in.x0[2] = in.height;
    in.feet = feetUnderShoulders(0, 0, 0, f.config().footholdHeight);
    in.reference = {1.0, 0.0, 0.0};
    mpc.update(in, gait);  // sizes the buffers
    long allocations = 0;
    int outer = 0;
    for (int k = 0; k < 30; ++k) {
      gait.roll();
      in.x0[6] = 0.03 * k;
      testing_support::NoMallocScope guard;
      (void)mpc.update(in, gait);
      allocations += guard.count();
      outer += mpc.lastResult().outerIterations;
    }
    EXPECT_EQ(allocations, 0) << variantName(v);
    EXPECT_GT(outer, 0) << variantName(v);  // the multipliers moved
  }
}
