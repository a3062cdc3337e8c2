// The MPC runs at 50 Hz inside the 1 kHz loop: after its first update (which sizes every buffer), an
// update allocates nothing. Built against ocp_nomalloc (EIGEN_RUNTIME_NO_MALLOC).
#include <gtest/gtest.h>

#include "ocp/mpc.hpp"
#include "support/allocation_guard.hpp"
#include "support/ocp_fixture.hpp"

using namespace ocp;

namespace {

// Allocations over 30 updates after the first (which sizes every buffer), v* = reference, the base
// speeding up by `acceleration` m/s per update; the work done (iterations, or multiplier updates).
struct Counted {
  long allocations = 0;
  int iterations = 0, outer = 0;
};
Counted countAllocations(DdpMpc& mpc, const CentroidalFormulation& f, const Twist2d& reference, double acceleration) {
  GaitSchedule gait(GaitType::Trot);
  MpcInput in;
  in.height = soloComHeight();
  in.x0[2] = in.height;
  in.feet = feetUnderShoulders(0, 0, 0, f.config().footholdHeight);
  in.reference = reference;
  mpc.update(in, gait);  // sizes the buffers
  Counted c;
  for (int k = 0; k < 30; ++k) {
    gait.roll();
    in.x0[6] = acceleration * k;
    testing_support::NoMallocScope guard;
    c.iterations += mpc.update(in, gait).iterations;
    c.allocations += guard.count();
    c.outer += mpc.lastResult().outerIterations;
  }
  return c;
}

}  // namespace

TEST(NoMalloc, MpcUpdatesDoNotAllocate) {
  for (Variant v : {Variant::Linear, Variant::Nonlinear, Variant::Footsteps}) {
    const CentroidalFormulation f(OcpConfig{}, soloConstants(), v);
    DdpMpc mpc(f, DdpSettings{});
    const Counted c = countAllocations(mpc, f, {0.3, 0.0, 0.1}, 0.01);
    EXPECT_EQ(c.allocations, 0) << variantName(v);
    EXPECT_GT(c.iterations, 0);  // the solver did work
  }
}

// The constrained DDP's updates, where the rows bind (accelerating to 1 m/s: the kinematic limit and
// the pyramid) and its multipliers, penalties and gains shift with the states, on both clocks (the wall
// clock's deadline checks included).
TEST(NoMalloc, ConstrainedDdpUpdatesDoNotAllocate) {
  for (auto [v, clock] : {std::pair{Variant::Linear, SolveClock::Model}, std::pair{Variant::Nonlinear, SolveClock::Model},
                          std::pair{Variant::Footsteps, SolveClock::Model}, std::pair{Variant::Footsteps, SolveClock::Wall}}) {
    const CentroidalFormulation f(OcpConfig{}, soloConstants(), v);
    DdpMpc mpc(f, DdpSettings{}, AlDdpSettings{}, clock);
    const Counted c = countAllocations(mpc, f, {1.0, 0.0, 0.0}, 0.03);
    EXPECT_EQ(c.allocations, 0) << variantName(v);
    EXPECT_GT(c.outer, 0) << variantName(v);  // the multipliers moved
  }
}

// The same with the height bound held and binding (d_lim 0.2 m, below the standing reach: the plans go
// down to the bound), the penalty DDP and the constrained DDP with its third row family.
TEST(NoMalloc, UpdatesWithTheHeightBoundDoNotAllocate) {
  OcpConfig bounded;
  bounded.heightBound = HeightBound::On;
  bounded.kinematicLimit = 0.2;
  const CentroidalFormulation f(bounded, soloConstants(), Variant::Footsteps);
  DdpMpc penalty(f, DdpSettings{}), constrained(f, DdpSettings{}, AlDdpSettings{});
  const Counted p = countAllocations(penalty, f, {1.0, 0.0, 0.0}, 0.03);
  const Counted c = countAllocations(constrained, f, {1.0, 0.0, 0.0}, 0.03);
  EXPECT_EQ(p.allocations, 0);
  EXPECT_EQ(c.allocations, 0);
  EXPECT_GT(c.outer, 0);  // the multipliers moved
}
