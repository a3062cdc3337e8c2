#include "ocp/ipopt_mpc.hpp"
#include "ocp/sparse_ldlt.hpp"

#include <gtest/gtest.h>
#include <chrono>

#include <map>
#include <thread>

#include "support/centroidal_loop.hpp"
#include "support/ocp_fixture.hpp"

using namespace ocp;

namespace Ipopt {  // (coin/IpUtils.hpp: the clocks Ipopt's task timers read; ours, ocp/src/ipopt_timers.cpp)
double CpuTime();
double SysTime();
}  // namespace Ipopt

namespace {

using testing_support::standingInput;

IpoptSettings precise() {
  IpoptSettings s;
  s.deadline = 0.0;
  s.options["tol"] = "1e-10";
  s.options["max_iter"] = "1000";
  return s;
}

class IpoptVariants : public ::testing::TestWithParam<Variant> {};

TEST_P(IpoptVariants, IpoptsOwnSecondOrderDerivativeCheckerFindsNoError) {
  OcpConfig config;
  config.horizon = 8;  // the checker's Hessian differences cost O(n²): a short horizon has every term
  const CentroidalFormulation f(config, soloConstants(), GetParam());
  IpoptMpc mpc(f, IpoptSettings{});
  GaitSchedule gait(GaitType::Trot);
  for (int k = 0; k < 9; ++k) gait.roll();  // a touchdown inside the 8 nodes
  const std::string report = mpc.checkDerivatives(standingInput({0.3, 0.1, 0.2}, 0.2), gait);
  EXPECT_NE(report.find("Starting derivative checker for second derivatives"), std::string::npos) << report;
  EXPECT_NE(report.find("No errors detected by derivative checker."), std::string::npos) << report;
  // The NLP reads a node's sparsity once per node shape (which feet stand, which footholds are
  // variables) and keeps it: after a gait period of updates every node of a horizon takes a pattern first
  // read at another node, at other values. The checker's finite differences cover the entries outside
  // the pattern too, so a pattern missing one is an error here.
  for (int k = 0; k < gait.nodesPerPeriod(); ++k, gait.roll()) (void)mpc.update(standingInput({0.3, 0.1, 0.2}, 0.2), gait);
  for (int k = 0; k < 5; ++k) gait.roll();  // (another phase than the first check's)
  const std::string cached = mpc.checkDerivatives(standingInput({0.3, 0.1, 0.2}, 0.2), gait);
  EXPECT_NE(cached.find("No errors detected by derivative checker."), std::string::npos) << cached;
}

INSTANTIATE_TEST_SUITE_P(Variants, IpoptVariants,
                         ::testing::Values(Variant::Linear, Variant::Nonlinear, Variant::Footsteps),
                         [](const auto& param) { return variantName(param.param); });

TEST(IpoptMpc, WithoutActiveConstraintsIpoptAndDdpAgree) {
  // The linear variant with no active constraint is an LQ problem: DDP solves it exactly (it equals the
  // KKT solve to 2e-13, see ddp_test); Ipopt's interior-point solution must be the same.
  const CentroidalFormulation f(OcpConfig{}, soloConstants(), Variant::Linear);
  IpoptMpc ipopt(f, precise());
  DdpMpc ddp(f, DdpSettings{});
  const GaitSchedule gait(GaitType::Trot);
  const MpcInput in = standingInput({0.3, 0.0, 0.2}, 0.3);
  const MpcSolution a = ipopt.update(in, gait);
  const MpcSolution b = ddp.update(in, gait);
  ASSERT_TRUE(a.ok) << a.status;
  ASSERT_TRUE(b.ok) << b.status;
  double dx = 0.0, df = 0.0;
  for (std::size_t k = 0; k < a.states.size(); ++k) dx = std::max(dx, (a.states[k] - b.states[k]).cwiseAbs().maxCoeff());
  for (std::size_t k = 0; k < a.forceTrajectory.size(); ++k) {
    for (int i = 0; i < kFeet; ++i) df = std::max(df, (a.forceTrajectory[k][i] - b.forceTrajectory[k][i]).cwiseAbs().maxCoeff());
  }
  std::printf("linear, no active constraint: Ipopt vs DDP, max |Δx| %.2e, max |Δf| %.2e N, costs %.10f / %.10f\n", dx, df,
              a.cost, b.cost);
  EXPECT_LT(dx, 1e-6);
  EXPECT_LT(df, 1e-6 * 25.0);  // relative to the force scale (f_max)
  EXPECT_NEAR(a.cost, b.cost, 1e-8);
}

TEST(IpoptMpc, HardConstraintsHoldWhereThePenaltyLetsThemGo) {
  // A large lateral velocity reference from rest: the tracking wants more lateral force than the
  // friction pyramid allows. (With heuristic footholds a 2 m/s reference is not even reachable under
  // the hard kinematic limit — Ipopt reports it infeasible — so the nonlinear variant gets 1 m/s.)
  for (auto [variant, vy] : {std::pair{Variant::Nonlinear, 1.0}, std::pair{Variant::Footsteps, 2.0}}) {
    const CentroidalFormulation f(OcpConfig{}, soloConstants(), variant);
    IpoptMpc ipopt(f, precise());
    DdpSettings ds;
    ds.maxIterations = 100;
    DdpMpc ddp(f, ds);
    const GaitSchedule gait(GaitType::Trot);
    const MpcInput in = standingInput({0.0, vy, 0.0});
    const MpcSolution a = ipopt.update(in, gait);
    const MpcSolution b = ddp.update(in, gait);
    ASSERT_TRUE(a.ok) << variantName(variant) << ": " << a.status;
    const double va = frictionViolation(f, a), vb = frictionViolation(f, b);
    const double ka = kinematicViolation(f, a), kb = kinematicViolation(f, b);
    double ratio = 0.0;
    for (std::size_t k = 0; k < a.forceTrajectory.size(); ++k) {
      for (int i = 0; i < kFeet; ++i) {
        if (a.contacts[k][i]) ratio = std::max(ratio, std::abs(a.forceTrajectory[k][i].y()) / a.forceTrajectory[k][i].z());
      }
    }
    std::printf("%s, v* = %.0f m/s sideways: friction-cone violation Ipopt %.2e N, DDP penalty %.2e N; kinematic "
                "Ipopt %.2e, DDP %.2e m²; Ipopt's largest |f_y|/f_z %.6f (mu = 0.9)\n",
                variantName(variant).c_str(), vy, va, vb, ka, kb, ratio);
    EXPECT_LE(va, 1e-6);
    EXPECT_LE(ka, 1e-6);
    EXPECT_NEAR(ratio, 0.9, 1e-6);  // the cone is active: the constraint is what limits the motion
    EXPECT_GT(vb, 1e-4);            // the penalty form trades slipping against tracking
  }
}

// Closed loop on the CVODE plant, accelerating to 0.5 m/s; the total iterations of `updates` updates.
int receding(CentroidalMpc& mpc, const CentroidalFormulation& f, int updates) {
  int total = 0;
  testing_support::runOnCentroidalPlant(
      mpc, f, soloConstants(), soloComHeight(), updates, [](int k) { return Twist2d{std::min(0.5, 0.02 * k), 0.0, 0.0}; },
      [&](const testing_support::LoopStep& step) {
        EXPECT_TRUE(step.solution.ok) << mpc.name() << " update " << step.k << ": " << step.solution.status;
        total += step.solution.iterations;
        return true;
      });
  return total;
}

TEST(IpoptMpc, WarmStartsNeedFewerIterations) {
  for (Variant v : {Variant::Linear, Variant::Footsteps}) {
    const CentroidalFormulation f(OcpConfig{}, soloConstants(), v);
    IpoptSettings warmSettings, coldSettings;
    warmSettings.deadline = coldSettings.deadline = 0.0;  // iterations, not time
    coldSettings.warmStart = false;
    IpoptMpc warm(f, warmSettings), cold(f, coldSettings);
    const int w = receding(warm, f, 50), c = receding(cold, f, 50);
    std::printf("%s, 50 receding-horizon updates: %d iterations warm-started, %d cold\n", variantName(v).c_str(), w, c);
    EXPECT_LT(w, c * 2 / 3);
  }
}

// Cold starts revisit the KKT patterns of a gait cycle with several pairings of weak diagonals each; the
// linear solver's per-thread cache holds them all, so after the first cycles no update runs AMD again
// (with room for 32 analyses the cache thrashed: the least recently used was always the next needed).
TEST(IpoptMpc, ColdStartsFindTheirGaitCyclesAnalysesCached) {
  const CentroidalFormulation f(OcpConfig{}, soloConstants(), Variant::Footsteps);
  IpoptSettings s;
  s.deadline = 0.0;
  s.warmStart = false;
  IpoptMpc mpc(f, s);
  constexpr int kCycle = 24;  // updates per gait period (GaitSchedule's trot of 24 nodes)
  std::vector<long> analyses;
  testing_support::runOnCentroidalPlant(
      mpc, f, soloConstants(), soloComHeight(), 6 * kCycle, [](int k) { return Twist2d{std::min(0.5, 0.02 * k), 0.0, 0.0}; },
      [&](const testing_support::LoopStep& step) {
        EXPECT_TRUE(step.solution.ok) << "update " << step.k << ": " << step.solution.status;
        if (step.k % kCycle == 0) analyses.push_back(SparseLdlt::analysesOnThisThread());
        return true;
      });
  analyses.push_back(SparseLdlt::analysesOnThisThread());
  std::printf("analyses per gait cycle of cold updates:");
  for (size_t c = 1; c < analyses.size(); ++c) std::printf(" %ld", analyses[c] - analyses[c - 1]);
  std::printf("\n");
  EXPECT_EQ(analyses.back() - analyses[analyses.size() - 3], 0) << "the last two cycles re-analysed";
}

// A start from the DDP plan of the same update (IpoptMpc::seed, the controller's ipopt_start: ddp):
// the same optimum as a start from the reference, in a fifth of the iterations; with a DDP plan that
// violates the friction pyramid, still Ipopt's own (hard) optimum.
TEST(IpoptMpc, ASeedFromTheDdpPlanReachesTheSameOptimumInFewerIterations) {
  auto distance = [](const MpcSolution& a, const MpcSolution& b) {
    double d = 0.0;
    for (std::size_t k = 0; k < a.states.size(); ++k) d = std::max(d, (a.states[k] - b.states[k]).cwiseAbs().maxCoeff());
    return d;
  };
  for (Variant v : {Variant::Linear, Variant::Nonlinear, Variant::Footsteps}) {
    const CentroidalFormulation f(OcpConfig{}, soloConstants(), v);
    IpoptSettings s;
    s.warmStart = false;  // every update a cold start: seeded, or from the reference
    s.deadline = s.coldDeadline = 0.0;
    IpoptSettings exact = precise();
    exact.warmStart = false;
    IpoptMpc seeded(f, s), reference(f, s), optimum(f, exact);
    DdpMpc ddp(f, DdpSettings{});
    int seededIterations = 0, referenceIterations = 0;
    double seededDistance = 0.0, referenceDistance = 0.0;  // from the optimum (tol 1e-10), max over updates
    testing_support::runOnCentroidalPlant(
        reference, f, soloConstants(), soloComHeight(), 20, [](int k) { return Twist2d{std::min(0.5, 0.05 * k), 0.0, 0.1}; },
        [&](const testing_support::LoopStep& step) {
          seeded.seed(ddp.update(step.input, step.gait));
          const MpcSolution& a = seeded.update(step.input, step.gait);
          const MpcSolution& o = optimum.update(step.input, step.gait);
          EXPECT_TRUE(a.ok && step.solution.ok && o.ok) << step.k << ": " << a.status << " / " << step.solution.status;
          seededIterations += a.iterations, referenceIterations += step.solution.iterations;
          seededDistance = std::max(seededDistance, distance(a, o));
          referenceDistance = std::max(referenceDistance, distance(step.solution, o));
          return true;
        });
    std::printf("%s, 20 cold updates: %d iterations seeded by the DDP plan, %d from the reference; largest state "
                "distance from the optimum (tol 1e-10) %.1e seeded, %.1e from the reference (both tol 1e-6)\n",
                variantName(v).c_str(), seededIterations, referenceIterations, seededDistance, referenceDistance);
    EXPECT_LT(seededIterations, referenceIterations / 2);
    EXPECT_LE(seededDistance, 2.0 * referenceDistance + 1e-4);
  }
  // a DDP plan that slips (the penalty form at 1 m/s sideways from rest): Ipopt's hard optimum all the same
  const CentroidalFormulation f(OcpConfig{}, soloConstants(), Variant::Nonlinear);
  const GaitSchedule gait(GaitType::Trot);
  const MpcInput in = standingInput({0.0, 1.0, 0.0});
  DdpMpc ddp(f, DdpSettings{});
  const MpcSolution& d = ddp.update(in, gait);
  ASSERT_GT(frictionViolation(f, d), 1e-4);
  IpoptMpc seeded(f, precise()), reference(f, precise());
  seeded.seed(d);
  const MpcSolution& a = seeded.update(in, gait);
  const MpcSolution& b = reference.update(in, gait);
  ASSERT_TRUE(a.ok && b.ok) << a.status << " / " << b.status;
  const double dx = distance(a, b);
  // (slower than from the reference, 107 iterations against 26 at tol 1e-10: the controller seeds only
  // with DDP plans that meet every hard constraint)
  std::printf("seeded by a DDP plan violating the pyramid by %.1e N: %d iterations (from the reference %d), friction "
              "%.1e N, |dx| %.1e\n", frictionViolation(f, d), a.iterations, b.iterations, frictionViolation(f, a), dx);
  EXPECT_LE(frictionViolation(f, a), 1e-6);
  EXPECT_LT(dx, 1e-5);
  // a plan of another horizon is refused, naming the sizes
  MpcSolution wrong = d;
  wrong.states.pop_back();
  EXPECT_THROW(seeded.seed(wrong), std::invalid_argument);
}

TEST(IpoptMpc, InfeasibleRequestsEndWithAClearStatus) {
  const GaitSchedule gait(GaitType::Trot);
  {
    OcpConfig config;
    config.kinematicLimit = 0.1;  // the feet cannot be reached from the base height at all
    const CentroidalFormulation f(config, soloConstants(), Variant::Footsteps);
    IpoptSettings s;
    s.constraints = "hard";
    s.deadline = s.coldDeadline = 0.5;
    IpoptMpc mpc(f, s);
    const MpcSolution& sol = mpc.update(standingInput({}), gait);
    std::printf("kinematic limit 0.1 m, hard: status '%s' after %d iterations\n", sol.status, sol.iterations);
    EXPECT_FALSE(sol.ok);
    EXPECT_STREQ(sol.status, "infeasible");
  }
  {
    OcpConfig config;
    config.fzMax = 10.0;  // below m g / 2 on a trot: the robot cannot be carried, it must sink
    const CentroidalFormulation f(config, soloConstants(), Variant::Nonlinear);
    IpoptSettings s;
    s.deadline = s.coldDeadline = 0.5;
    IpoptMpc mpc(f, s);
    const MpcSolution& sol = mpc.update(standingInput({}), gait);
    std::printf("f_max 10 N on a trot: status '%s', %.3f s, predicted height change %.3f m over the horizon\n",
                sol.status, sol.solveSeconds, sol.states.back()[2] - sol.states.front()[2]);
    // feasible, and it sinks: two stance feet at the 10 N bound leave m g − 20 N = 4.5 N unsupported,
    // 1.8 m/s² downwards, ½ a T² = 0.207 m over the 0.48 s horizon
    ASSERT_TRUE(sol.ok) << sol.status;
    EXPECT_LE(frictionViolation(f, sol), 1e-6);
    for (const auto& node : sol.forceTrajectory) {
      for (const Vector3& fi : node) EXPECT_LE(fi.z(), 10.0 + 1e-6);
    }
    EXPECT_NEAR(sol.forces[0].z() + sol.forces[1].z() + sol.forces[2].z() + sol.forces[3].z(), 20.0, 0.05);
    EXPECT_NEAR(sol.states.back()[2] - sol.states.front()[2], -0.207, 0.02);
  }
}

// The elastic mode (the default): the least-violating plan where the hard problem has none, the
// hard-constrained plan where it has one.
TEST(IpoptMpc, ElasticModeGivesTheLeastViolatingPlanWhereTheHardOneIsInfeasible) {
  const GaitSchedule gait(GaitType::Trot);
  OcpConfig config;
  config.kinematicLimit = 0.1;  // unreachable: the hard form is infeasible (above)
  config.heightBound = HeightBound::Auto;  // the least-violation profile: on here, no standing plan meets 0.1 m
  const CentroidalFormulation f(config, soloConstants(), Variant::Footsteps);
  IpoptSettings s;  // elastic, default deadlines: iteration budgets on the model clock
  s.liftWarmSlacks = true, s.feasibleAtDeadline = 1e-4, s.recoverAfterLeastViolation = true;  // (the profile)
  const int warmBudget = s.timeModel.iterationsWithin(s.deadline), coldBudget = s.timeModel.iterationsWithin(s.coldDeadline);
  IpoptMpc mpc(f, s);
  const MpcSolution& sol = mpc.update(standingInput({}), gait);
  const double violation = kinematicViolation(f, sol);
  std::printf("kinematic limit 0.1 m, elastic: status '%s' after %d iterations, violation %.4f m², friction %.2e N\n",
              sol.status, sol.iterations, violation, frictionViolation(f, sol));
  ASSERT_TRUE(sol.ok) << sol.status;
  EXPECT_LE(sol.iterations, coldBudget);  // within the cold budget (iterations, not time)
  EXPECT_GT(violation, 1e-3);             // it is reported, not hidden
  EXPECT_LE(frictionViolation(f, sol), 1e-6);  // the pyramid stays exact
  // least violation: a 100× heavier slack weight barely changes it (the ℓ1 penalty is exact already)
  IpoptSettings heavy = s;
  heavy.elasticWeight *= 100.0;
  IpoptMpc mpc2(f, heavy);
  const MpcSolution& sol2 = mpc2.update(standingInput({}), gait);
  ASSERT_TRUE(sol2.ok) << sol2.status;
  EXPECT_NEAR(kinematicViolation(f, sol2), violation, 0.01 * violation);
  // The next (warm) updates. On a plant that follows the plan (x_0 ← the plan's own x_1) the CoM goes down
  // to its height bound and no further (the knees could not follow: OcpConfig::heightDrop): each warm
  // update converges within its budget, the violation falls to the least one at that height and stays.
  // On a robot held at the standing state (x_0 back there every update) every warm start ends within its
  // budget too, never "infeasible"; without a deadline they converge to the cold solve's least violation
  // (the iterations are printed).
  IpoptSettings unbounded = s;
  unbounded.deadline = 0.0;
  unbounded.options["max_iter"] = "1000";
  IpoptMpc follower(f, s), free(f, unbounded);
  GaitSchedule g = gait;
  Vector12 next = follower.update(standingInput({}), g).states[1];
  (void)free.update(standingInput({}), g);
  double last = violation;
  for (int k = 0; k < 10; ++k) {
    g.roll();
    MpcInput following = standingInput({});
    following.x0 = next;
    const MpcSolution& a = follower.update(following, g);
    next = a.states[1];
    const MpcSolution& w = mpc.update(standingInput({}), g);
    const MpcSolution& u = free.update(standingInput({}), g);
    std::printf("  warm %d: following the plan %s after %d iterations (violation %.4f m²); standing %s after %d "
                "(%.4f m²), without a deadline %s after %d (%.4f m²)\n", k, a.status, a.iterations,
                kinematicViolation(f, a), w.status, w.iterations, kinematicViolation(f, w), u.status, u.iterations,
                kinematicViolation(f, u));
    ASSERT_TRUE(a.ok) << k << ": " << a.status;
    EXPECT_LE(a.iterations, warmBudget) << k;
    EXPECT_LE(kinematicViolation(f, a), last + 1e-6) << k;  // the crouch brings the feet nearer
    EXPECT_LE(heightViolation(f, a), 1e-6) << k;              // down to the bound, not below
    last = kinematicViolation(f, a);
    EXPECT_LE(w.iterations, warmBudget) << k;
    EXPECT_TRUE(w.ok || std::string(w.status) == "deadline") << k << ": " << w.status;
    ASSERT_TRUE(u.ok) << k << ": " << u.status;
    EXPECT_NEAR(kinematicViolation(f, u), violation, 0.01 * violation) << k;
  }
  // at the bound after ten updates (0.2 s): still out of reach, by what the last 3 cm would have given
  Vector12 low = next;
  EXPECT_NEAR(low[2], standingInput({}).x0[2] - config.heightDrop, 2e-3);
  EXPECT_GT(last, 1e-3);
  EXPECT_LT(last, 0.8 * violation);
}

TEST(IpoptMpc, ElasticModePlansTheUnreachableSidewaysReference) {
  // 2 m/s sideways from rest with heuristic footholds: out of reach under the kinematic limit, so the
  // hard form is infeasible; the elastic one plans it, with its violation, in a bounded cold solve
  const CentroidalFormulation f(OcpConfig{}, soloConstants(), Variant::Nonlinear);
  const GaitSchedule gait(GaitType::Trot);
  const MpcInput in = standingInput({0.0, 2.0, 0.0});
  IpoptSettings hard = precise();
  hard.constraints = "hard";
  hard.coldDeadline = 0.0;  // (no deadline: let it prove infeasibility)
  IpoptMpc h(f, hard);
  const MpcSolution& a = h.update(in, gait);
  IpoptSettings elastic;  // the MPC's defaults: on the model clock, the cold budget in iterations
  IpoptMpc e(f, elastic);
  const MpcSolution& b = e.update(in, gait);
  std::printf("2 m/s sideways, heuristic footholds: hard '%s' after %d iterations; elastic '%s' after %d, kinematic "
              "violation %.4f m², friction %.1e N\n", a.status, a.iterations, b.status, b.iterations,
              kinematicViolation(f, b), frictionViolation(f, b));
  EXPECT_STREQ(a.status, "infeasible");
  ASSERT_TRUE(b.ok) << b.status;
  EXPECT_LE(b.iterations, elastic.timeModel.iterationsWithin(elastic.coldDeadline));
  EXPECT_GT(kinematicViolation(f, b), 1e-4);  // reported, not hidden
  EXPECT_LE(frictionViolation(f, b), 1e-6);   // the pyramid stays exact
}

TEST(IpoptMpc, ElasticModeEqualsTheHardPlanWhereThatIsFeasible) {
  // 1 m/s sideways (nonlinear): the friction cone binds; the kinematic rows are near but feasible
  for (auto [variant, vy] : {std::pair{Variant::Nonlinear, 1.0}, std::pair{Variant::Footsteps, 2.0}}) {
    const CentroidalFormulation f(OcpConfig{}, soloConstants(), variant);
    IpoptSettings hard = precise(), elastic = precise();
    // both to the optimum: tol 1e-14 on the unscaled problem (at Ipopt's tol 1e-10 on its gradient-scaled
    // problem the two stop 1e-8 apart in cost and 1e-4 apart in the flat force directions)
    for (IpoptSettings* s : {&hard, &elastic}) s->options["tol"] = "1e-14", s->options["nlp_scaling_method"] = "none";
    hard.constraints = "hard";
    // (no bound relaxation: Ipopt's 1e-8 relaxation of s ≥ 0 and of the rows would differ between the two)
    hard.options["bound_relax_factor"] = elastic.options["bound_relax_factor"] = "0";
    IpoptMpc a(f, hard), b(f, elastic);
    const GaitSchedule gait(GaitType::Trot);
    const MpcSolution sa = a.update(standingInput({0.0, vy, 0.0}), gait);
    const MpcSolution sb = b.update(standingInput({0.0, vy, 0.0}), gait);
    ASSERT_TRUE(sa.ok && sb.ok) << sa.status << " " << sb.status;
    double dx = 0.0, df = 0.0, dr = 0.0;
    for (std::size_t k = 0; k < sa.states.size(); ++k) {
      dx = std::max(dx, (sa.states[k] - sb.states[k]).cwiseAbs().maxCoeff());
      for (int i = 0; i < kFeet; ++i) dr = std::max(dr, (sa.footholds[k][i] - sb.footholds[k][i]).cwiseAbs().maxCoeff());
    }
    for (std::size_t k = 0; k < sa.forceTrajectory.size(); ++k) {
      for (int i = 0; i < kFeet; ++i) df = std::max(df, (sa.forceTrajectory[k][i] - sb.forceTrajectory[k][i]).cwiseAbs().maxCoeff());
    }
    double drop = 0.0;
    for (std::size_t k = 0; k < sa.states.size(); ++k) drop = std::max(drop, sa.reference[k][2] - sa.states[k][2]);
    std::printf("%s %.0f m/s sideways: elastic vs hard, max |Δx| %.1e, |Δf| %.1e N, |Δr| %.1e m, costs %.10f / %.10f, "
                "kinematic violation %.1e / %.1e, lowest CoM %.4f m below the reference\n",
                variantName(variant).c_str(), vy, dx, df, dr, sa.cost, sb.cost, kinematicViolation(f, sa),
                kinematicViolation(f, sb), drop);
    // The same plan: states, forces and footholds to 1e-8, the same cost, no kinematic violation.
    EXPECT_NEAR(sa.cost, sb.cost, 1e-12 * sa.cost);
    EXPECT_LE(kinematicViolation(f, sb), 1e-9);
    EXPECT_LE(frictionViolation(f, sb), 1e-6);
    EXPECT_LT(dx, 1e-8);
    EXPECT_LT(df, 1e-8);
    EXPECT_LT(dr, 1e-8);
  }
}

// A push (the plant's velocity changed by 0.5 m/s sideways between two updates): with recovery_deviation
// the next warm start is a recovery (recovery_options: a larger barrier and pushes); without, a plain
// warm start. Both plan every update; the iterations of the updates after the push are printed.
TEST(IpoptMpc, APushMakesTheNextWarmStartARecovery) {
  const CentroidalFormulation f(OcpConfig{}, soloConstants(), Variant::Footsteps);
  for (const double deviation : {0.05, 0.0}) {
    IpoptSettings s;
    s.deadline = 0.0;  // (iterations, not a budget)
    s.recoveryDeviation = deviation;
    IpoptMpc mpc(f, s);
    std::map<int, std::string> starts;
    int after = 0;
    testing_support::runOnCentroidalPlant(
        mpc, f, soloConstants(), soloComHeight(), 32, [](int) { return Twist2d{}; },
        [&](const testing_support::LoopStep& st) {
          EXPECT_TRUE(st.solution.ok) << st.k << " " << st.solution.status;
          starts[st.k] = st.solution.start;
          if (st.k >= 20) after += st.solution.iterations;
          return true;
        },
        [](int k, sim::CentroidalPlant& plant) {
          if (k != 20) return;
          sim::CentroidalPlant::State pushed = plant.state();
          pushed.v.y() += 0.5;
          plant.reset(pushed);
        });
    std::printf("recovery_deviation %.2f: the 12 updates from the push took %d iterations\n", deviation, after);
    EXPECT_EQ(starts[0], "cold");
    EXPECT_EQ(starts[19], "warm");  // (calm: the plant follows the plan)
    EXPECT_EQ(starts[20], deviation > 0.0 ? "recovery" : "warm");
  }
}

// Options Ipopt accepts one by one but refuses together at a solve (Invalid_Option): an error naming
// the option maps, not a run on the fallback.
TEST(IpoptMpc, OptionsIpoptRefusesTogetherAreAnError) {
  const CentroidalFormulation f(OcpConfig{}, soloConstants(), Variant::Linear);
  IpoptSettings s;
  s.warmOptions["mehrotra_algorithm"] = "yes";  // (needs options the warm start does not set)
  IpoptMpc mpc(f, s);
  try {
    mpc.update(standingInput({0.2, 0.0, 0.0}), GaitSchedule(GaitType::Trot));
    FAIL() << "the refused combination was not reported";
  } catch (const robot::config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("refused the combination of its options"), std::string::npos) << e.what();
  }
}

TEST(IpoptMpc, RecoverySettingsAreCheckedByName) {
  IpoptSettings s;
  s.recoveryDeviation = -0.1;
  EXPECT_THROW(s.validate(), robot::config::ConfigError);
  s.recoveryDeviation = 0.05;
  s.recoveryOptions["mu_strategy"] = "adaptive";  // not a warm option: the next warm start would keep it
  try {
    s.validate();
    FAIL() << "a recovery option outside warm_options was accepted";
  } catch (const robot::config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("recovery_options.mu_strategy"), std::string::npos) << e.what();
  }
}

TEST(IpoptMpc, OnTheModelClockADeadlineIsAnIterationBudget) {
  const CentroidalFormulation f(OcpConfig{}, soloConstants(), Variant::Footsteps);
  IpoptSettings s;
  s.timeModel = {0.002, 0.001};
  s.coldDeadline = 0.005;  // 3 iterations: a cold footstep solve needs ~11
  IpoptMpc mpc(f, s);
  const MpcSolution& sol = mpc.update(standingInput({0.4, 0.0, 0.0}), GaitSchedule(GaitType::Trot));
  EXPECT_FALSE(sol.ok);
  EXPECT_STREQ(sol.status, "deadline");
  EXPECT_EQ(sol.iterations, 3);
  EXPECT_DOUBLE_EQ(sol.modelSeconds, 0.005);
  // with room for the cold start it finishes; its modelled time is its iterations'
  s.coldDeadline = 0.1;
  IpoptMpc mpc2(f, s);
  GaitSchedule gait(GaitType::Trot);
  const MpcSolution& cold = mpc2.update(standingInput({0.4, 0.0, 0.0}), gait);
  EXPECT_TRUE(cold.ok);
  EXPECT_GT(cold.iterations, 3);
  EXPECT_DOUBLE_EQ(cold.modelSeconds, 0.002 + 0.001 * cold.iterations);
}

TEST(IpoptMpc, OnTheWallClockADeadlineStopsTheSolve) {
  // (what a real-time run uses; the status is asserted, never a time)
  const CentroidalFormulation f(OcpConfig{}, soloConstants(), Variant::Footsteps);
  IpoptSettings s;
  s.coldDeadline = 1e-6;
  IpoptMpc mpc(f, s, SolveClock::Wall);
  const MpcSolution& sol = mpc.update(standingInput({0.4, 0.0, 0.0}), GaitSchedule(GaitType::Trot));
  EXPECT_FALSE(sol.ok);
  EXPECT_STREQ(sol.status, "deadline");
  EXPECT_LE(sol.iterations, 1);
}

// A receding-horizon run of `updates` warm-started solves (0.3 m/s forward, the trot rolling).
struct HorizonRun {
  std::vector<std::string> status;
  std::vector<int> iterations;
  std::vector<MpcSolution> plans;
};
HorizonRun recedingHorizon(const CentroidalFormulation& f, const std::string& solver, int updates, double vx = 0.3,
                           const std::map<std::string, std::string>& options = {}) {
  IpoptSettings s;
  s.deadline = 0.0;
  s.options["linear_solver"] = solver;
  for (const auto& [name, value] : options) s.options[name] = value;
  IpoptMpc mpc(f, s);
  GaitSchedule gait(GaitType::Trot);
  HorizonRun run;
  for (int k = 0; k < updates; ++k, gait.roll()) {
    const MpcSolution& p = mpc.update(standingInput({vx, 0.0, 0.0}, vx * std::min(1.0, k / 5.0)), gait);
    run.status.push_back(p.status), run.iterations.push_back(p.iterations), run.plans.push_back(p);
  }
  return run;
}

TEST_P(IpoptVariants, OurLinearSolverGivesMumpsesIteratesAndPlans) {
  const CentroidalFormulation f(OcpConfig{}, soloConstants(), GetParam());
  const HorizonRun ours = recedingHorizon(f, "ldlt", 12), mumps = recedingHorizon(f, "mumps", 12);
  int itOurs = 0, itMumps = 0;
  double worst = 0.0;
  for (size_t k = 0; k < ours.plans.size(); ++k) {
    SCOPED_TRACE("update " + std::to_string(k));
    EXPECT_EQ(ours.status[k], mumps.status[k]);
    EXPECT_NEAR(ours.iterations[k], mumps.iterations[k], std::max(1.0, 0.1 * mumps.iterations[k]));
    itOurs += ours.iterations[k], itMumps += mumps.iterations[k];
    worst = std::max(worst, planDifference(ours.plans[k], mumps.plans[k]));
  }
  EXPECT_NEAR(itOurs, itMumps, 0.1 * itMumps);
  EXPECT_LT(worst, 1e-8);
  // Ipopt's arrays sized exactly to our estimate: where the factor outgrows them we ask for more (IFLAG
  // −3 / −4) and Ipopt factorises again: the same plans. On a new thread the estimate is the one made
  // before any analysis (none cached there), on this one the size of the pattern's last analysis.
  const std::map<std::string, std::string> exact{{"ma27_la_init_factor", "1"}, {"ma27_liw_init_factor", "1"}};
  HorizonRun fresh;
  std::thread([&] { fresh = recedingHorizon(f, "ldlt", 12, 0.3, exact); }).join();
  const HorizonRun tight = recedingHorizon(f, "ldlt", 12, 0.3, exact);
  for (size_t k = 0; k < ours.plans.size(); ++k) {
    EXPECT_EQ(planDifference(tight.plans[k], ours.plans[k]), 0.0) << k;
    EXPECT_EQ(planDifference(fresh.plans[k], ours.plans[k]), 0.0) << k;
  }
  std::printf("%s: %d iterations with ldlt, %d with MUMPS; plans differ by %.1e at most\n", variantName(GetParam()).c_str(),
              itOurs, itMumps, worst);
}

TEST(IpoptMpc, ConcurrentSolvesWithOurSolverRunUnlockedAndGiveTheSequentialPlans) {
  // ours keeps its factor in Ipopt's own arrays and its workspace per thread: no lock, same results;
  // MUMPS (not thread-safe) runs serialised by the process-wide lock
  const CentroidalFormulation f(OcpConfig{}, soloConstants(), Variant::Footsteps);
  for (const std::string solver : {"ldlt", "mumps"}) {
    SCOPED_TRACE(solver);
    std::vector<HorizonRun> sequential, parallel(2);
    for (int t = 0; t < 2; ++t) sequential.push_back(recedingHorizon(f, solver, 6, 0.1 + 0.2 * t));
    std::vector<std::thread> threads;
    for (int t = 0; t < 2; ++t) threads.emplace_back([&, t] { parallel[t] = recedingHorizon(f, solver, 6, 0.1 + 0.2 * t); });
    for (auto& th : threads) th.join();
    for (int t = 0; t < 2; ++t) {
      for (size_t k = 0; k < sequential[t].plans.size(); ++k) {
        EXPECT_STREQ(parallel[t].plans[k].status, "success");
        EXPECT_EQ(planDifference(parallel[t].plans[k], sequential[t].plans[k]), 0.0);  // bit for bit
      }
    }
  }
}

TEST(IpoptMpc, AnOptionIpoptRejectsIsNamed) {
  const CentroidalFormulation f(OcpConfig{}, soloConstants(), Variant::Linear);
  IpoptSettings s;
  s.options["tolerance"] = "1e-6";
  try {
    IpoptMpc mpc(f, s);
    FAIL() << "an unknown Ipopt option was accepted";
  } catch (const robot::config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("'tolerance'"), std::string::npos) << e.what();
  }
  s.options.erase("tolerance");
  s.options["mu_strategy"] = "sideways";
  EXPECT_THROW(IpoptMpc(f, s), robot::config::ConfigError);
  s.options.erase("mu_strategy");
  s.options["linear_solver"] = "ma57";  // (ours or MUMPS only)
  try {
    IpoptMpc mpc(f, s);
    FAIL() << "an unknown linear solver was accepted";
  } catch (const robot::config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("options.linear_solver"), std::string::npos) << e.what();
  }
  s.options.erase("linear_solver");  // (removed with `~`: Ipopt would pick its own, unlocked)
  try {
    IpoptMpc mpc(f, s);
    FAIL() << "a removed linear solver was accepted";
  } catch (const robot::config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("options.linear_solver"), std::string::npos) << e.what();
  }
}

}  // namespace

// Ipopt 3.11 reads two CPU clocks (a getrusage each) at every timed task's start and end; ours read the
// monotonic clock (no system call) and give 0 for the system time. Counted and compared, not timed.
TEST(IpoptMpc, IpoptsTaskTimersReadTheMonotonicClock) {
  auto monotonic = [] { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); };
  const long r0 = ipoptTimerReadingsOnThisThread();
  const double before = monotonic(), cpu = Ipopt::CpuTime(), after = monotonic();
  EXPECT_GE(cpu, before);  // the monotonic clock, between two readings of it
  EXPECT_LE(cpu, after);
  EXPECT_EQ(Ipopt::SysTime(), 0.0);
  EXPECT_EQ(ipoptTimerReadingsOnThisThread() - r0, 2);
  // Ipopt calls ours (libipopt binds to them through its PLT): a solve reads them
  const CentroidalFormulation f(OcpConfig{}, soloConstants(), Variant::Footsteps);
  IpoptMpc mpc(f, IpoptSettings{});
  const long r1 = ipoptTimerReadingsOnThisThread();
  const MpcSolution& sol = mpc.update(standingInput({0.3, 0.0, 0.0}), GaitSchedule(GaitType::Trot));
  ASSERT_TRUE(sol.ok) << sol.status;
  const long readings = ipoptTimerReadingsOnThisThread() - r1;
  std::printf("one cold update (%d iterations): %ld readings of the clocks by Ipopt's timers\n", sol.iterations, readings);
  EXPECT_GT(readings, 10 * sol.iterations);
  EXPECT_GT(mpc.lastTiming().total, 0.0);
}
