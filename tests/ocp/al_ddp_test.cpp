// The constrained DDP (augmented Lagrangian over our FDDP, AlDdpSettings): it holds the same
// constraints as Ipopt's hard NLP, and where they bind its plan is Ipopt's hard optimum.
#include "ocp/ipopt_mpc.hpp"

#include <gtest/gtest.h>

#include "robot/config.hpp"
#include "support/centroidal_loop.hpp"
#include "support/ocp_fixture.hpp"

using namespace ocp;

namespace {

using testing_support::standingInput;

// Ipopt to its hard optimum (as in ipopt_mpc_test: tol 1e-14 unscaled, no bound relaxation).
IpoptSettings hardOptimum() {
  IpoptSettings s;
  s.deadline = s.coldDeadline = 0.0;
  s.constraints = "hard";
  s.options["tol"] = "1e-14";
  s.options["nlp_scaling_method"] = "none";
  s.options["bound_relax_factor"] = "0";
  s.options["max_iter"] = "1000";
  return s;
}

// The constrained DDP to tight tolerances, without a budget.
AlDdpSettings tight() {
  AlDdpSettings s;
  s.deadline = s.coldDeadline = 0.0;
  s.maxIterations = s.coldMaxIterations = 2000;
  s.stationarityTolerance = 1e-16;
  s.violationTolerance = 1e-9;
  // the MPC's penalties are capped low, for well-scaled steps within a 10-iteration budget; an exact
  // solve gets a larger kinematic ρ, for fewer outer iterations
  s.penaltyInit.kinematic = 1e3;
  s.penaltyMax.kinematic = 1e6;
  return s;
}

// Relative differences of two plans: states, forces (to f_max) and footholds.
struct PlanGap {
  double states = 0.0, forces = 0.0, footholds = 0.0;
};
PlanGap relativeGap(const MpcSolution& a, const MpcSolution& b) {
  PlanGap g;
  for (std::size_t k = 0; k < a.states.size(); ++k) {
    g.states = std::max(g.states, (a.states[k] - b.states[k]).cwiseAbs().maxCoeff() / (1.0 + a.states[k].cwiseAbs().maxCoeff()));
    for (int i = 0; i < kFeet; ++i) {  // (a swing foot's next foothold is no decision of node k)
      if (a.contacts[k][i]) g.footholds = std::max(g.footholds, (a.footholds[k][i] - b.footholds[k][i]).cwiseAbs().maxCoeff());
    }
  }
  for (std::size_t k = 0; k < a.forceTrajectory.size(); ++k) {
    for (int i = 0; i < kFeet; ++i) {
      g.forces = std::max(g.forces, (a.forceTrajectory[k][i] - b.forceTrajectory[k][i]).cwiseAbs().maxCoeff() / 25.0);
    }
  }
  return g;
}

// Active rows of a plan: friction rows within 1e-7 N of their bound, kinematic rows within 1e-7 m², height
// rows within 1e-7 m.
struct ActiveRows {
  int friction = 0, kinematic = 0, height = 0;
};
ActiveRows activeRows(const CentroidalFormulation& f, const MpcSolution& s) {
  int fr = 0, kin = 0, h = 0;
  for (std::size_t k = 0; k < s.states.size(); ++k) {
    NodeSpec node = f.makeNode(s.contacts[k], s.footholds[k], s.reference[k]);
    if (k < s.forceTrajectory.size()) {
      for (int i = 0; i < kFeet; ++i) {
        if (!s.contacts[k][i]) continue;
        const auto g = f.frictionMatrix() * s.forceTrajectory[k][i] - f.frictionBound();
        fr += static_cast<int>((g.array() > -1e-7).count());
      }
    }
    if (k == 0) continue;
    StateVector x(f.nx());
    x.head<12>() = s.states[k];
    if (f.nx() == 20) {
      for (int i = 0; i < kFeet; ++i) x.segment<2>(12 + 2 * i) = s.footholds[k][i].head<2>();
    }
    for (int i = 0; i < kFeet; ++i) {
      if (s.contacts[k][i] && f.kinematic(node, i, x, 1.0, nullptr, nullptr) > -1e-7) ++kin;
    }
    if (f.height(node, x) > -1e-7) ++h;
  }
  return {fr, kin, h};
}

struct Binding {
  Variant variant;
  double vx0;
  Twist2d reference;
  double kinematicLimit, heightDrop;
  const char* what;
};

// A diverged iterate (rows violated beyond kDivergedViolation) is no plan, whatever its gaps
TEST(AlDdp, ADivergedIterateIsNoPlan) {
  DdpResult r;
  r.status = DdpStatus::Diverged;
  r.feasible = true;
  EXPECT_FALSE(r.ok());
  EXPECT_STREQ(toString(DdpStatus::Diverged), "diverged");
}

TEST(AlDdp, WhereConstraintsBindItsPlanIsIpoptsHardOptimum) {
  const Binding cases[] = {
      {Variant::Linear, 0.0, {0.0, 1.0, 0.0}, 0.235, 0.03, "1 m/s sideways from rest: the pyramid binds"},
      {Variant::Nonlinear, 0.0, {0.0, 1.0, 0.0}, 0.235, 0.03, "1 m/s sideways from rest: the pyramid binds"},
      {Variant::Footsteps, 0.0, {0.0, 2.0, 0.0}, 0.235, 0.03, "2 m/s sideways from rest: the pyramid binds"},
      {Variant::Linear, 1.0, {1.0, 0.0, 0.0}, 0.235, 0.05, "1 m/s forward: the kinematic limit binds"},
      {Variant::Nonlinear, 1.0, {1.0, 0.0, 0.0}, 0.235, 0.05, "1 m/s forward: the kinematic limit binds"},
      {Variant::Footsteps, 1.0, {1.0, 0.0, 0.0}, 0.22, 0.03, "1 m/s forward, d_lim 0.22 m: the kinematic limit binds"},
  };
  const GaitSchedule gait(GaitType::Trot);
  for (const Binding& c : cases) {
    OcpConfig config;
    config.kinematicLimit = c.kinematicLimit;
    config.heightBound = HeightBound::On;  // (auto leaves it off at these limits: the height rows tested too)
    config.heightDrop = c.heightDrop;
    const CentroidalFormulation f(config, soloConstants(), c.variant);
    IpoptMpc ipopt(f, hardOptimum());
    DdpSettings inner;
    DdpMpc al(f, inner, tight());
    const MpcInput in = standingInput(c.reference, c.vx0);
    const MpcSolution a = ipopt.update(in, gait);
    const MpcSolution b = al.update(in, gait);
    const auto [fr, kin, h] = activeRows(f, a);
    const PlanGap g = relativeGap(a, b);
    std::printf("%s %s, height drop %.2f m: Ipopt '%s' (%d it), AL-DDP '%s' (%d it, %d outer); active rows %d friction, "
                "%d kinematic, %d height; relative gap states %.1e, forces %.1e, footholds %.1e m; costs %.10f / %.10f; "
                "violation %.1e N, %.1e m², %.1e m\n",
                variantName(c.variant).c_str(), c.what, c.heightDrop, a.status, a.iterations, b.status, b.iterations,
                al.lastResult().outerIterations, fr, kin, h, g.states, g.forces, g.footholds, a.cost, b.cost,
                frictionViolation(f, b), kinematicViolation(f, b), heightViolation(f, b));
    ASSERT_TRUE(a.ok) << a.status;
    ASSERT_TRUE(b.ok) << b.status;
    EXPECT_STREQ(b.status, "converged");
    EXPECT_GT(fr + kin, 0) << "no constraint binds: the case tests nothing";
    EXPECT_LE(g.states, 1e-5);
    EXPECT_LE(g.forces, 1e-5);
    EXPECT_LE(g.footholds, 1e-5);
    EXPECT_NEAR(b.cost, a.cost, 1e-9 * a.cost);
    EXPECT_LE(frictionViolation(f, b), 1e-7);
    EXPECT_LE(kinematicViolation(f, b), 1e-7);
  }
}

TEST(AlDdp, WhereNoConstraintBindsItEqualsPenaltyFreeDdp) {
  // 0.3 m/s forward from 0.3 m/s: no row active. The constrained DDP's multipliers stay 0 and its
  // problem is the penalty-free one, solved by the same FDDP.
  const GaitSchedule gait(GaitType::Trot);
  for (Variant v : {Variant::Linear, Variant::Nonlinear, Variant::Footsteps}) {
    OcpConfig free;
    free.frictionWeight = free.kinematicWeight = free.heightWeight = 0.0;
    const CentroidalFormulation f(free, soloConstants(), v);
    DdpSettings ds;
    ds.maxIterations = 500;
    ds.stopTolerance = 1e-16;
    DdpMpc ddp(f, ds), al(f, DdpSettings{}, tight());
    const MpcInput in = standingInput({0.3, 0.0, 0.1}, 0.3);
    const MpcSolution a = ddp.update(in, gait);
    const MpcSolution b = al.update(in, gait);
    const auto [fr, kin, h] = activeRows(f, a);
    const PlanGap g = relativeGap(a, b);
    double lambda = 0.0;
    for (int k = 0; k <= f.config().horizon; ++k) {
      lambda = std::max({lambda, al.multipliers(k).kinematic.maxCoeff(), al.multipliers(k).height});
      for (const auto& row : al.multipliers(k).friction) lambda = std::max(lambda, row.maxCoeff());
    }
    std::printf("%s, nothing binds: DDP '%s' (%d it), AL-DDP '%s' (%d it, %d outer); gaps %.1e / %.1e / %.1e; "
                "largest multiplier %.1e\n", variantName(v).c_str(), a.status, a.iterations, b.status, b.iterations,
                al.lastResult().outerIterations, g.states, g.forces, g.footholds, lambda);
    ASSERT_STREQ(a.status, "converged");
    ASSERT_STREQ(b.status, "converged");
    EXPECT_EQ(fr + kin + h, 0);
    EXPECT_EQ(lambda, 0.0);
    EXPECT_LE(g.states, 1e-8);  // (both stopped at Σ‖Q_u‖² ≤ 1e-16)
    EXPECT_LE(g.forces, 1e-8);
    EXPECT_LE(g.footholds, 1e-8);
    EXPECT_NEAR(a.cost, b.cost, 1e-12 * a.cost);
  }
}

TEST(AlDdp, AnUnreachableLimitGivesTheLeastViolatingPlanAndSaysSo) {
  // d_lim 0.1 m, standing: out of reach (the hard NLP is infeasible). The multipliers of the violated
  // rows reach their cap, Ipopt's elastic weight, where ψ is the same exact ℓ1 penalty as Ipopt's
  // elastic slacks: the same least-violating plan, reported.
  const GaitSchedule gait(GaitType::Trot);
  OcpConfig config;
  config.kinematicLimit = 0.1;
  const CentroidalFormulation f(config, soloConstants(), Variant::Footsteps);
  IpoptSettings elastic = hardOptimum();
  elastic.constraints = "elastic";
  AlDdpSettings s = tight();
  s.stationarityTolerance = 1e-10;  // (with multipliers of 1e4, Σ‖Q_u‖² has a rounding floor near 1e-13)
  s.violationTolerance = 1e-7;
  ASSERT_EQ(s.multiplierMax.kinematic, elastic.elasticWeight);
  IpoptMpc ipopt(f, elastic);
  DdpMpc al(f, DdpSettings{}, s);
  const MpcSolution a = ipopt.update(standingInput({}), gait);
  const MpcSolution b = al.update(standingInput({}), gait);
  const PlanGap g = relativeGap(a, b);
  std::printf("d_lim 0.1 m: Ipopt elastic '%s' (%d it) violation %.6f m²; AL-DDP '%s' (%d it, %d outer) violation "
              "%.6f m², friction %.1e N, penalties %.0e / %.0e; plan gaps %.1e / %.1e / %.1e; costs %.8f / %.8f\n",
              a.status, a.iterations, kinematicViolation(f, a), b.status, b.iterations, al.lastResult().outerIterations,
              kinematicViolation(f, b), frictionViolation(f, b), al.penalty().friction, al.penalty().kinematic, g.states,
              g.forces, g.footholds, a.cost, b.cost);
  ASSERT_TRUE(a.ok) << a.status;
  EXPECT_TRUE(b.ok) << b.status;
  EXPECT_STREQ(b.status, "least-violation");
  EXPECT_GT(kinematicViolation(f, b), 1e-3);  // reported, not hidden
  EXPECT_LE(frictionViolation(f, b), s.violationTolerance);
  EXPECT_NEAR(kinematicViolation(f, b), kinematicViolation(f, a), 1e-4 * kinematicViolation(f, a));
  EXPECT_LE(g.states, 1e-4);
  EXPECT_LE(g.forces, 1e-4);
  double capped = 0.0;
  for (int k = 1; k <= config.horizon; ++k) capped = std::max(capped, al.multipliers(k).kinematic.maxCoeff());
  EXPECT_EQ(capped, s.multiplierMax.kinematic);
}

TEST(AlDdp, WarmStartsNeedFewerIterations) {
  // Accelerating to 1 m/s on the CVODE plant, where the kinematic limit binds: the warm start (states,
  // forces, gains, multipliers and penalties shifted) against a cold start at every update (both
  // converge fully).
  const CentroidalFormulation f(OcpConfig{}, soloConstants(), Variant::Footsteps);
  // the iterations of 60 updates, and their largest violation
  auto run = [&](bool coldEachUpdate) {
    DdpMpc mpc(f, DdpSettings{}, tight());
    int total = 0;
    double violation = 0.0;
    testing_support::runOnCentroidalPlant(
        mpc, f, soloConstants(), soloComHeight(), 60, testing_support::rampToOneMetrePerSecond,
        [&](const testing_support::LoopStep& step) {
          if (!coldEachUpdate) {
            EXPECT_TRUE(step.solution.ok) << "update " << step.k << ": " << step.solution.status;
          }
          total += step.solution.iterations;
          violation = std::max({violation, frictionViolation(f, step.solution), kinematicViolation(f, step.solution)});
          if (coldEachUpdate) mpc.reset();
          return true;
        });
    return std::pair{total, violation};
  };
  const auto [w, vw] = run(false);
  const int cold = run(true).first;
  std::printf("60 updates to 1 m/s: %d iterations warm-started (largest violation %.1e), %d from scratch\n", w, vw, cold);
  EXPECT_LT(w, cold * 3 / 4);
  EXPECT_LE(vw, 1e-7);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

TEST(AlDdp, WithinItsBudgetItPlansEveryUpdateAndReportsItsViolation) {
  // The MPC's own settings (the warm budget on the model clock) accelerating to 1 m/s, where the
  // kinematic limit binds: every plan ok and within the budget, its violations reported. Against the
  // paper's penalty DDP on the same run: the median violation of either family no larger; the largest
  // (a few updates that end at the budget) printed, not asserted (docs/al-ddp.md).
  for (Variant v : {Variant::Linear, Variant::Nonlinear, Variant::Footsteps}) {
    const CentroidalFormulation f(OcpConfig{}, soloConstants(), v);
    const AlDdpSettings s;
    const int warmBudget = std::min(s.maxIterations, s.timeModel.iterationsWithin(s.deadline));
    DdpMpc constrained(f, DdpSettings{}, s), penalty(f, DdpSettings{});
    struct Run {
      int worst = 0, converged = 0;
      std::vector<double> friction, kinematic;
    } runs[2];
    for (int which = 0; which < 2; ++which) {
      DdpMpc& mpc = which == 0 ? constrained : penalty;
      Run& run = runs[which];
      testing_support::runOnCentroidalPlant(
          mpc, f, soloConstants(), soloComHeight(), 100, testing_support::rampToOneMetrePerSecond,
          [&](const testing_support::LoopStep& step) {
            EXPECT_TRUE(step.solution.ok) << mpc.name() << " " << step.k << ": " << step.solution.status;
            if (step.k > 0) run.worst = std::max(run.worst, step.solution.iterations);
            run.converged += std::string(step.solution.status) == "converged";
            run.friction.push_back(frictionViolation(f, step.solution));
            run.kinematic.push_back(kinematicViolation(f, step.solution));
            return true;
          });
    }
    auto largest = [](const std::vector<double>& x) { return *std::max_element(x.begin(), x.end()); };
    std::printf("%s, 100 updates to 1 m/s: AL-DDP %d converged, at most %d iterations (budget %d), violation median / "
                "largest friction %.1e / %.1e N, kinematic %.1e / %.1e m²; penalty DDP friction %.1e / %.1e N, "
                "kinematic %.1e / %.1e m²\n", variantName(v).c_str(), runs[0].converged, runs[0].worst, warmBudget,
                median(runs[0].friction), largest(runs[0].friction), median(runs[0].kinematic), largest(runs[0].kinematic),
                median(runs[1].friction), largest(runs[1].friction), median(runs[1].kinematic), largest(runs[1].kinematic));
    EXPECT_LE(runs[0].worst, warmBudget);
    EXPECT_LE(median(runs[0].friction), median(runs[1].friction));
    EXPECT_LE(median(runs[0].kinematic), median(runs[1].kinematic));
  }
}

TEST(AlDdp, OnTheModelClockADeadlineIsAnIterationBudgetAndTheStoppedPlanSaysWhy) {
  // 1 m/s sideways from rest (linear): far from converged after a few iterations. A deadline of
  // 0.5 ms with the declared 0.25 ms + 0.05 ms per iteration is a budget of 5 (the cold one here).
  const CentroidalFormulation f(OcpConfig{}, soloConstants(), Variant::Linear);
  AlDdpSettings s;
  s.coldDeadline = 0.5e-3;
  const int budget = s.timeModel.iterationsWithin(s.coldDeadline);
  ASSERT_EQ(budget, 5);
  DdpMpc mpc(f, DdpSettings{}, s);
  const MpcSolution& plan = mpc.update(standingInput({0.0, 1.0, 0.0}), GaitSchedule(GaitType::Trot));
  std::printf("1 m/s sideways, budget %d: '%s' after %d iterations, violation %.2e (friction %.2e N)\n", budget,
              plan.status, plan.iterations, mpc.lastResult().violation, frictionViolation(f, plan));
  EXPECT_STREQ(plan.status, "max-iterations");
  EXPECT_LE(plan.iterations, budget);
  EXPECT_TRUE(plan.ok);  // a rollout of its controls, its violation reported
  EXPECT_GT(mpc.lastResult().violation, s.violationTolerance);
  EXPECT_NEAR(plan.modelSeconds, s.timeModel.seconds(plan.iterations), 1e-15);
}

TEST(AlDdp, OnTheWallClockADeadlineStopsTheSolve) {
  // a deadline no solve can meet (1 µs) with a budget of 10 000 iterations: stopped by the clock
  const CentroidalFormulation f(OcpConfig{}, soloConstants(), Variant::Footsteps);
  AlDdpSettings s = tight();
  s.coldDeadline = 1e-6;
  s.coldMaxIterations = 10000;
  DdpMpc mpc(f, DdpSettings{}, s, SolveClock::Wall);
  const MpcSolution& plan = mpc.update(standingInput({0.0, 2.0, 0.0}), GaitSchedule(GaitType::Trot));
  std::printf("wall clock, 1 µs: '%s' after %d iterations in %.2f ms\n", plan.status, plan.iterations,
              1e3 * plan.solveSeconds);
  EXPECT_STREQ(plan.status, "max-iterations");
  EXPECT_LE(plan.iterations, 3);  // the first backward pass and the stop
}

TEST(AlDdp, BadSettingsAreRefusedNamingTheKey) {
  auto refused = [](const std::string& yaml, const std::string& key) {
    try {
      (void)robot::config::parse<AlDdpSettings>(yaml, "al_ddp");
      ADD_FAILURE() << yaml << ": accepted";
    } catch (const robot::config::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  refused("penalty_init: {friction: -1}", "penalty_init.friction");
  refused("penalty_growth: 1", "penalty_growth");
  refused("penalty_growth: .nan", "penalty_growth");
  refused("multiplier_max: {kinematic: .nan}", "multiplier_max.kinematic");
  refused("violation_tolerance: 0", "violation_tolerance");
  refused("penalty_max: {friction: 1}", "penalty_max.friction");
  refused("max_iterations: 0", "max_iterations");
  refused("penalty: 3", "penalty");
  EXPECT_NO_THROW((void)robot::config::parse<AlDdpSettings>("penalty_growth: 5", "al_ddp"));
}

}  // namespace
