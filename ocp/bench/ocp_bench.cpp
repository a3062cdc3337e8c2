// MPC speed. The inputs of a closed-loop run (the forward scenario on the CVODE centroidal plant) are
// recorded once and replayed, so every timed update is a genuine warm-started one.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <functional>
#include <map>
#include <string>
#include <cmath>
#include <memory>

#include <dmumps_c.h>

#include "ocp/ipopt_mpc.hpp"
#include "ocp/offline.hpp"
#include "ocp/mpc.hpp"
#include "ocp/sparse_ldlt.hpp"
#include "robot/robot.hpp"
#include "support/centroidal_loop.hpp"

namespace {

using namespace ocp;

const RobotConstants& constants() {
  static const RobotConstants c = RobotConstants::fromModel(robot::solo12::loadModel(), robot::solo12::qInit());
  return c;
}

struct Recording {
  std::vector<MpcInput> inputs;  // update k runs at gait phase k mod 24
};

// Every MPC input of `updates` updates in closed loop on the CVODE plant with v* = reference(k).
Recording record(CentroidalMpc& mpc, const CentroidalFormulation& f, int updates,
                 const std::function<Twist2d(int)>& reference) {
  Recording rec;
  testing_support::runOnCentroidalPlant(mpc, f, constants(), constants().comHeight, updates, reference,
                                        [&](const testing_support::LoopStep& step) {
                                          rec.inputs.push_back(step.input);
                                          return true;
                                        });
  return rec;
}

// The forward scenario in closed loop with the DDP MPC (or the Ipopt one); returns every MPC input.
Recording record(Variant variant, int horizon, bool ipopt = false) {
  OcpConfig config;
  config.horizon = horizon;
  const CentroidalFormulation f(config, constants(), variant);
  IpoptSettings is;
  is.deadline = 0.0;
  std::unique_ptr<CentroidalMpc> mpc;
  if (ipopt) {
    mpc = std::make_unique<IpoptMpc>(f, is);
  } else {
    mpc = std::make_unique<DdpMpc>(f, DdpSettings{});
  }
  const VelocityProfile profile = VelocityProfile::named("forward");
  return record(*mpc, f, static_cast<int>(std::lround(profile.duration() / config.dt)),
                [&](int k) { return profile.at(k * config.dt); });
}

// Per-update statistics of replaying a recording through an MPC, one benchmark iteration per replay.
struct ReplayStats {
  std::vector<double> seconds;
  double iterations = 0.0;
  int updates = 0, failures = 0;
};

// Replays `count` recorded updates (all by default); the first update of a warm-started run is cold and
// is left out of the times when `skipFirst`.
void replay(CentroidalMpc& mpc, const Recording& rec, ReplayStats& stats, int count = -1, bool skipFirst = false,
            const std::function<void(const MpcSolution&)>& afterEach = {}) {
  GaitSchedule gait(GaitType::Trot);
  mpc.reset();
  const int n = count < 0 ? static_cast<int>(rec.inputs.size()) : count;
  for (int k = 0; k < n; ++k) {
    const MpcSolution& s = mpc.update(rec.inputs[k], gait);
    if (k > 0 || !skipFirst) stats.seconds.push_back(s.solveSeconds);
    stats.iterations += s.iterations;
    stats.failures += !s.ok;
    ++stats.updates;
    if (afterEach && (k > 0 || !skipFirst)) afterEach(s);
    gait.roll();
  }
}

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * (v.size() - 1) + 0.5))];
}

// One iteration = one whole replay of the 10 s scenario (500 warm-started updates); counters report the
// per-update median and p95 (µs) and the mean iterations per update.
void BM_DdpMpcUpdate(benchmark::State& st) {
  const Variant variant = static_cast<Variant>(st.range(0));
  const Recording rec = record(variant, 24);
  const CentroidalFormulation f(OcpConfig{}, constants(), variant);
  DdpMpc mpc(f, DdpSettings{});
  ReplayStats r;
  for (auto _ : st) replay(mpc, rec, r);
  st.counters["median_us"] = 1e6 * percentile(r.seconds, 0.5);
  st.counters["p95_us"] = 1e6 * percentile(r.seconds, 0.95);
  st.counters["iterations"] = r.iterations / r.updates;
  if (r.failures) st.SkipWithError("an MPC update failed");
  st.SetLabel(variantName(variant));
}
BENCHMARK(BM_DdpMpcUpdate)->Arg(0)->Arg(1)->Arg(2)->ArgName("variant")->Unit(benchmark::kMillisecond)->Iterations(3);

// The cost of one FDDP iteration (derivatives, backward pass, forward rollout): a mid-scenario problem
// solved with the stopping test disabled and a fixed number of iterations, at several horizons.
void BM_DdpIteration(benchmark::State& st) {
  const Variant variant = static_cast<Variant>(st.range(0));
  const int horizon = static_cast<int>(st.range(1));
  const Recording rec = record(variant, horizon);
  OcpConfig config;
  config.horizon = horizon;
  const CentroidalFormulation f(config, constants(), variant);
  DdpSettings settings;
  settings.maxIterations = 10;
  settings.stopTolerance = 0.0;
  settings.gapTolerance = -1.0;  // every step a full infeasible-mode step: exactly 10 iterations
  DdpMpc mpc(f, settings);
  GaitSchedule gait(GaitType::Trot);
  const int k0 = 250;  // 5 s: walking at 0.8 m/s
  for (int k = 0; k < k0; ++k) gait.roll();
  int iterations = 0;
  for (auto _ : st) iterations += mpc.update(rec.inputs[k0], gait).iterations;
  st.counters["us_per_iteration"] = benchmark::Counter(
      iterations, benchmark::Counter::kIsRate | benchmark::Counter::kInvert, benchmark::Counter::kIs1000);
  st.SetLabel(variantName(variant) + " N=" + std::to_string(horizon));
}
BENCHMARK(BM_DdpIteration)
    ->ArgsProduct({{0, 1, 2}, {24}})
    ->ArgsProduct({{1}, {12, 48, 96}})
    ->ArgNames({"variant", "horizon"})
    ->Unit(benchmark::kMicrosecond);

// The three ways to hold the constraints on the same recorded updates, where they bind: the footstep
// MPC (or another variant) in closed loop on the CVODE plant accelerating to 1 m/s (0.04 m/s per update)
// and holding it, the kinematic limit active at the stance feet and the pyramid at the steepest
// accelerations; 500 updates recorded with the penalty DDP, replayed through the penalty DDP (arg 0),
// Ipopt (1: warm-started, its MPC deadline as an iteration budget) and the constrained DDP (2: its MPC
// settings). Counters: per-update median and p99 (ms), iterations, µs per iteration, the largest and
// median violation of the plans (friction N, kinematic m²). (At 1 m/s Ipopt's plans of the footstep MPC
// have active kinematic rows and, accelerating, active pyramid rows: al_ddp_test.)
void BM_ConstraintHandling(benchmark::State& st) {
  const Variant variant = static_cast<Variant>(st.range(0));
  const int solver = static_cast<int>(st.range(1));
  const CentroidalFormulation f(OcpConfig{}, constants(), variant);
  DdpMpc recorder(f, DdpSettings{});
  const Recording rec = record(recorder, f, 500, testing_support::rampToOneMetrePerSecond);
  std::unique_ptr<CentroidalMpc> mpc;
  if (solver == 0) mpc = std::make_unique<DdpMpc>(f, DdpSettings{});
  if (solver == 1) mpc = std::make_unique<IpoptMpc>(f, IpoptSettings{});
  if (solver == 2) mpc = std::make_unique<DdpMpc>(f, DdpSettings{}, AlDdpSettings{});
  ReplayStats r;
  std::vector<double> friction, kinematic;
  for (auto _ : st) {
    replay(*mpc, rec, r, -1, true, [&](const MpcSolution& s) {
      friction.push_back(frictionViolation(f, s));
      kinematic.push_back(kinematicViolation(f, s));
    });
  }
  double total = 0.0;
  for (double t : r.seconds) total += t;
  st.counters["median_ms"] = 1e3 * percentile(r.seconds, 0.5);
  st.counters["p99_ms"] = 1e3 * percentile(r.seconds, 0.99);
  st.counters["iterations"] = r.iterations / r.updates;
  st.counters["us_per_iteration"] = 1e6 * total / std::max(1.0, r.iterations);
  st.counters["friction_max_N"] = percentile(friction, 1.0);
  st.counters["friction_median_N"] = percentile(friction, 0.5);
  st.counters["kinematic_max_m2"] = percentile(kinematic, 1.0);
  st.counters["kinematic_median_m2"] = percentile(kinematic, 0.5);
  st.counters["failures"] = r.failures;
  st.SetLabel(variantName(variant) + (solver == 0 ? " penalty-ddp" : solver == 1 ? " ipopt" : " al-ddp"));
}
BENCHMARK(BM_ConstraintHandling)
    ->ArgsProduct({{2, 0, 1}, {0, 1, 2}})
    ->ArgNames({"variant", "solver"})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

const char* solverName(int64_t s) { return s == 0 ? "ldlt" : "mumps"; }

// The Ipopt hard-constraint MPC on the same recorded inputs: warm-started (arg 1 = 1) or cold, no deadline
// (full solves to tol 1e-6), with our linear solver (arg 2 = 0) or MUMPS (1). Counters: per-update
// median, p99 (ms), iterations, failures, the clock readings of Ipopt's task timers.
void BM_IpoptMpcUpdate(benchmark::State& st) {
  const Variant variant = static_cast<Variant>(st.range(0));
  const bool warm = st.range(1) == 1;
  const Recording rec = record(variant, 24, true);  // the Ipopt MPC's own closed loop (with ldlt)
  const CentroidalFormulation f(OcpConfig{}, constants(), variant);
  IpoptSettings settings;
  settings.deadline = 0.0;
  settings.warmStart = warm;
  settings.options["linear_solver"] = solverName(st.range(2));
  IpoptMpc mpc(f, settings);
  ReplayStats r;
  IpoptMpc::Timing share;  // Ipopt's timers summed over the replay, as shares of its total
  const long factorisationsBefore = SparseLdlt::factorisationsOnThisThread();
  const long readingsBefore = ipoptTimerReadingsOnThisThread();
  for (auto _ : st) {
    replay(mpc, rec, r, warm ? -1 : 100, warm, [&](const MpcSolution&) {
      const IpoptMpc::Timing t = mpc.lastTiming();
      share.total += t.total, share.kkt += t.kkt, share.analysis += t.analysis;
      share.factorisation += t.factorisation, share.backsolve += t.backsolve;
    });
  }
  st.counters["kkt_share"] = share.kkt / share.total;
  st.counters["factor_share"] = share.factorisation / share.total;
  st.counters["analysis_share"] = share.analysis / share.total;
  st.counters["backsolve_share"] = share.backsolve / share.total;
  st.counters["median_ms"] = 1e3 * percentile(r.seconds, 0.5);
  st.counters["p99_ms"] = 1e3 * percentile(r.seconds, 0.99);
  st.counters["iterations"] = r.iterations / r.updates;
  st.counters["failures"] = r.failures;
  st.counters["timer_readings"] = static_cast<double>(ipoptTimerReadingsOnThisThread() - readingsBefore) / r.updates;
  if (st.range(2) == 0) {
    st.counters["factorisations"] = static_cast<double>(SparseLdlt::factorisationsOnThisThread() - factorisationsBefore) / r.updates;
  }
  st.SetLabel(variantName(variant) + (warm ? " warm " : " cold ") + solverName(st.range(2)));
}
BENCHMARK(BM_IpoptMpcUpdate)
    ->ArgsProduct({{0, 1, 2}, {1, 0}, {0, 1}})
    ->ArgNames({"variant", "warm", "solver"})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

// Ipopt started from the DDP plan of the same update (the controller's ipopt_start: ddp): on each
// recorded input the DDP first, its plan seeding Ipopt when it meets every hard constraint, else Ipopt's
// own start: its warm start (arg 1 = 1, the closed loop's case) or the reference (0: every update cold,
// as after failures; 100 updates). Full solves, our linear solver. Counters as BM_IpoptMpcUpdate's, for
// Ipopt's solve alone, and the DDP's median; `seeded` the share of updates started from the DDP plan.
void BM_IpoptSeededUpdate(benchmark::State& st) {
  const Variant variant = static_cast<Variant>(st.range(0));
  const bool warm = st.range(1) == 1;
  const Recording rec = record(variant, 24, true);
  const CentroidalFormulation f(OcpConfig{}, constants(), variant);
  IpoptSettings settings;
  settings.deadline = settings.coldDeadline = 0.0;
  settings.warmStart = warm;
  IpoptMpc mpc(f, settings);
  DdpMpc ddp(f, DdpSettings{});
  const int n = warm ? static_cast<int>(rec.inputs.size()) : 100;
  std::vector<double> ipopt, ddpSeconds;
  int iterations = 0, failures = 0, seeded = 0;
  for (auto _ : st) {
    GaitSchedule gait(GaitType::Trot);
    mpc.reset();
    ddp.reset();
    for (int k = 0; k < n; ++k) {
      const MpcSolution& d = ddp.update(rec.inputs[k], gait);
      if (meetsHardConstraints(f, d)) mpc.seed(d), ++seeded;
      const MpcSolution& s = mpc.update(rec.inputs[k], gait);
      ipopt.push_back(s.solveSeconds);
      ddpSeconds.push_back(d.solveSeconds);
      iterations += s.iterations;
      failures += !s.ok;
      gait.roll();
    }
  }
  const double updates = static_cast<double>(ipopt.size());
  st.counters["median_ms"] = 1e3 * percentile(ipopt, 0.5);
  st.counters["p99_ms"] = 1e3 * percentile(ipopt, 0.99);
  st.counters["ddp_median_ms"] = 1e3 * percentile(ddpSeconds, 0.5);
  st.counters["iterations"] = iterations / updates;
  st.counters["seeded"] = seeded / updates;
  st.counters["failures"] = failures;
  st.SetLabel(variantName(variant) + (warm ? " warm" : " cold") + ", started from the DDP plan");
}
BENCHMARK(BM_IpoptSeededUpdate)
    ->ArgsProduct({{0, 1, 2}, {1, 0}})
    ->ArgNames({"variant", "warm"})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

// Updates no plan can satisfy (issue 12): the footstep MPC with a kinematic limit of 0.1 m (the feet
// are ~0.2 m below the shoulders) on the recorded inputs of the nominal closed loop, 100 updates.
// Before (arg 0): hard constraints, MUMPS, its time model then (2.5 ms + 2.4 ms per iteration: 5 warm
// iterations, 40 cold), a failed update never warm-started from. After (arg 1): elastic rows, ours, the
// deadlines at the controller's 20 ms budget less the DDP's worst case, 0.65 ms (wbc's primarySettings).
// Counters: wall time per update.
void BM_InfeasibleUpdate(benchmark::State& st) {
  const bool after = st.range(0) == 1;
  const Recording rec = record(Variant::Footsteps, 24, true);
  OcpConfig config;
  config.kinematicLimit = 0.1;
  const CentroidalFormulation f(config, constants(), Variant::Footsteps);
  IpoptSettings s;
  if (after) {  // the controller's budget less the DDP's worst case (it is solved first)
    const DdpSettings ddp;
    s.deadline = s.coldDeadline = 0.02 - ddp.timeModel.seconds(ddp.maxIterations);
  } else {
    s.deadline = 0.015;  // (the warm deadline then)
    s.constraints = "hard";
    s.options["linear_solver"] = "mumps";
    s.timeModel = {2.5e-3, 2.4e-3};
  }
  IpoptMpc mpc(f, s);
  ReplayStats r;
  std::map<std::string, int> statuses;
  for (auto _ : st) replay(mpc, rec, r, 100, false, [&](const MpcSolution& sol) { ++statuses[sol.status]; });
  st.counters["median_ms"] = 1e3 * percentile(r.seconds, 0.5);
  st.counters["p99_ms"] = 1e3 * percentile(r.seconds, 0.99);
  st.counters["iterations"] = r.iterations / r.updates;
  st.counters["plans"] = r.updates - r.failures;
  std::string label = after ? "elastic, ldlt, deadlines 19.35 ms:" : "hard, mumps, its time model then:";
  for (const auto& [name, count] : statuses) label += " " + name + " " + std::to_string(count);
  st.SetLabel(label);
}
BENCHMARK(BM_InfeasibleUpdate)->Arg(0)->Arg(1)->ArgName("after")->Unit(benchmark::kMillisecond)->Iterations(1);

// Recovery after a push, on the CVODE plant: the footstep Ipopt MPC trots in place with the controller's
// warm budget (19.35 ms of its time model: 20 iterations); before update 48 + 3 p (p = 0..7: 8 phases of
// the 0.48 s trot) the plant's velocity jumps by J / m sideways, J = 1, 2, 3 N·s. Per push: the
// iterations Ipopt spends from the push to its first plan within the budget, summed over the updates (a
// solve its budget stops continues at the next). Counters: their median and p99 over the 24 pushes, and
// the pushes never recovered within 12 updates. Arg: recovery start off (0) or on (1, the default).
void BM_RecoveryAfterPush(benchmark::State& st) {
  const CentroidalFormulation f(OcpConfig{}, constants(), Variant::Footsteps);
  IpoptSettings s;
  const DdpSettings ddp;
  s.deadline = s.coldDeadline = 0.02 - ddp.timeModel.seconds(ddp.maxIterations);
  if (st.range(0) == 0) s.recoveryDeviation = 0.0;
  std::vector<double> recover;
  int never = 0;
  for (auto _ : st) {
    recover.clear(), never = 0;
    for (const double impulse : {1.0, 2.0, 3.0}) {
      for (int phase = 0; phase < 8; ++phase) {
        IpoptMpc mpc(f, s);
        const int pushAt = 48 + 3 * phase;
        int spent = 0;
        bool recovered = false;
        testing_support::runOnCentroidalPlant(
            mpc, f, constants(), constants().comHeight, pushAt + 12, [](int) { return Twist2d{}; },
            [&](const testing_support::LoopStep& step) {
              if (step.k < pushAt || recovered) return !recovered;
              spent += step.solution.iterations;
              recovered = step.solution.ok;
              return !recovered;
            },
            [&](int k, sim::CentroidalPlant& plant) {
              if (k != pushAt) return;
              sim::CentroidalPlant::State pushed = plant.state();
              pushed.v.y() += impulse / constants().mass;
              plant.reset(pushed);
            });
        if (recovered) {
          recover.push_back(spent);
        } else {
          ++never;
        }
      }
    }
  }
  st.counters["recover_median"] = recover.empty() ? 0.0 : percentile(recover, 0.5);
  st.counters["recover_p99"] = recover.empty() ? 0.0 : percentile(recover, 0.99);
  st.counters["never"] = never;
  st.SetLabel(st.range(0) ? "recovery start past 0.05 m/s" : "plain warm starts");
}
BENCHMARK(BM_RecoveryAfterPush)->Arg(0)->Arg(1)->ArgName("recovery")->Unit(benchmark::kMillisecond)->Iterations(1);

// Offline planning: a profile of N nodes (accelerating to 0.5 m/s and turning) solved once, cold, every
// foothold free; N = 500 is the 10 s forward scenario itself. fresh:1 empties our solver's caches before
// each plan, as in the first plan of a process (which also first touches its memory).
void BM_OfflinePlan(benchmark::State& st) {
  const int N = static_cast<int>(st.range(0));
  const CentroidalFormulation f(OcpConfig{}, constants(), Variant::Footsteps);
  const VelocityProfile profile = N == 500 ? VelocityProfile::named("forward")
                                           : VelocityProfile({{0, 0, 0, 0}, {N * 0.02 - 1.0, 0.5, 0.0, 0.3}});
  IpoptSettings settings = offlineSettings();
  settings.options["linear_solver"] = solverName(st.range(1));
  const double h = constants().comHeight;
  int iterations = 0;
  bool ok = true;
  const long analysesBefore = SparseLdlt::analysesOnThisThread();
  const long factorisationsBefore = SparseLdlt::factorisationsOnThisThread();
  const bool fresh = st.range(2) == 1;
  for (auto _ : st) {
    if (fresh) SparseLdlt::forgetAnalysesOnThisThread();
    const OfflineTrajectory t = planOffline(f, profile, GaitType::Trot, settings, h);
    iterations = t.plan.iterations;
    ok = ok && t.plan.ok;
  }
  st.counters["iterations"] = iterations;
  if (st.range(1) == 0) {  // (ours; the first plan of a pattern on this thread analyses it, repeats reuse that)
    st.counters["factorisations"] = benchmark::Counter(
        static_cast<double>(SparseLdlt::factorisationsOnThisThread() - factorisationsBefore), benchmark::Counter::kAvgIterations);
    st.counters["analyses"] = benchmark::Counter(static_cast<double>(SparseLdlt::analysesOnThisThread() - analysesBefore),
                                                 benchmark::Counter::kAvgIterations);
  }
  st.counters["us_per_node"] = benchmark::Counter(N, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  if (!ok) st.SkipWithError("the offline plan failed");
  st.SetLabel(std::string(solverName(st.range(1))) + (fresh ? ", caches emptied" : ""));
}
BENCHMARK(BM_OfflinePlan)
    ->ArgsProduct({{60, 125, 250, 500}, {0, 1}, {0}})
    ->Args({500, 0, 1})
    ->ArgNames({"nodes", "solver", "fresh"})
    ->Unit(benchmark::kMillisecond);

// One KKT system of the footstep MPC as Ipopt builds it (captured at the first factorisation of the
// 61st warm update of the closed loop): factorise + solve, ours (arg 0; arg 2: pivot threshold 0.01)
// against MUMPS (arg 1) with
// Ipopt's settings for it (AMD, pivot threshold 1e-6, scaling 77, no refinement), analysis done once.
const KktMatrix& footstepKkt() {
  static const KktMatrix kkt = [] {
    const Recording rec = record(Variant::Footsteps, 24, true);
    const CentroidalFormulation f(OcpConfig{}, constants(), Variant::Footsteps);
    IpoptSettings settings;
    settings.deadline = 0.0;
    IpoptMpc mpc(f, settings);
    GaitSchedule gait(GaitType::Trot);
    KktMatrix m;
    for (int k = 0; k <= 60; ++k) {
      if (k == 60) captureNextIpoptKkt(&m);
      mpc.update(rec.inputs[k], gait);
      gait.roll();
    }
    return m;
  }();
  return kkt;
}

void BM_KktFactorSolve(benchmark::State& st) {
  const KktMatrix& kkt = footstepKkt();
  std::vector<double> b(kkt.n), rhs(kkt.n);
  for (int i = 0; i < kkt.n; ++i) b[i] = std::sin(1.0 + i);
  auto fill = [&] { std::copy(b.begin(), b.end(), rhs.begin()); };  // (the right-hand side computed once)
  if (st.range(0) != 1) {
    const double u = st.range(0) == 0 ? 1e-8 : 1e-2;  // Ipopt's ma27_pivtol, or MUMPS's usual threshold
    SparseLdlt ldlt;
    ldlt.analyse(kkt.n, kkt.rows, kkt.cols);
    for (auto _ : st) {
      ldlt.factorize(kkt.values, u);
      fill();
      ldlt.solve(rhs.data());
      benchmark::DoNotOptimize(rhs.data());
    }
    // the relative residual ‖A x − b‖∞ / (‖A‖max ‖x‖∞ + ‖b‖∞) of the last solve
    std::vector<double> ax(kkt.n, 0.0);
    double amax = 0.0, xmax = 0.0, bmax = 0.0, res = 0.0;
    for (std::size_t t = 0; t < kkt.values.size(); ++t) {
      const int i = kkt.rows[t], j = kkt.cols[t];
      ax[i] += kkt.values[t] * rhs[j];
      if (i != j) ax[j] += kkt.values[t] * rhs[i];
      amax = std::max(amax, std::abs(kkt.values[t]));
    }
    for (int i = 0; i < kkt.n; ++i) {
      res = std::max(res, std::abs(ax[i] - b[i])), xmax = std::max(xmax, std::abs(rhs[i])), bmax = std::max(bmax, std::abs(b[i]));
    }
    st.counters["log10_residual"] = std::log10(res / (amax * xmax + bmax));  // (beyond the counters' SI prefixes)
    st.counters["delayed"] = ldlt.delayedPivots();
    st.counters["fronts"] = ldlt.fronts();
    st.counters["factor_reals"] = static_cast<double>(ldlt.factorEntries());
    st.counters["negative"] = ldlt.negativeEigenvalues();
    st.SetLabel(u == 1e-8 ? "ldlt, u = 1e-8" : "ldlt, u = 0.01");
  } else {
    DMUMPS_STRUC_C id{};
    id.job = -1, id.par = 1, id.sym = 2, id.comm_fortran = -987654;  // (USE_COMM_WORLD)
    dmumps_c(&id);
    std::vector<int> irn(kkt.rows), jcn(kkt.cols);
    for (int& i : irn) ++i;
    for (int& j : jcn) ++j;
    std::vector<double> a(kkt.values);
    id.n = kkt.n, id.nnz = static_cast<MUMPS_INT8>(a.size()), id.irn = irn.data(), id.jcn = jcn.data(), id.a = a.data();
    id.icntl[0] = id.icntl[1] = id.icntl[2] = id.icntl[3] = -1;  // silent
    id.icntl[5] = 7, id.icntl[6] = 0, id.icntl[7] = 77, id.icntl[9] = 0, id.icntl[13] = 10;
    id.cntl[0] = 1e-6;
    id.job = 1;
    dmumps_c(&id);
    for (auto _ : st) {
      id.job = 2;
      dmumps_c(&id);
      fill();
      id.rhs = rhs.data();
      id.job = 3;
      dmumps_c(&id);
      benchmark::DoNotOptimize(rhs.data());
    }
    st.counters["negative"] = id.infog[11];
    if (id.infog[0] < 0) st.SkipWithError("MUMPS failed");
    id.job = -2;
    dmumps_c(&id);
    st.SetLabel("mumps");
  }
  st.counters["n"] = kkt.n;
  st.counters["nonzeros"] = static_cast<double>(kkt.values.size());
}
BENCHMARK(BM_KktFactorSolve)->Arg(0)->Arg(1)->Arg(2)->ArgName("solver")->Unit(benchmark::kMicrosecond);

// The first factorise + solve of a pattern (our solver's caches emptied each time: the pattern, its
// analysis, then the numbers), on the footstep MPC's KKT system (problem 0) and on the first of the
// 500-node offline plan (problem 1).
const KktMatrix& offlineKkt() {
  static const KktMatrix kkt = [] {
    const CentroidalFormulation f(OcpConfig{}, constants(), Variant::Footsteps);
    KktMatrix m;
    captureNextIpoptKkt(&m);
    planOffline(f, VelocityProfile::named("forward"), GaitType::Trot, offlineSettings(), constants().comHeight);
    return m;
  }();
  return kkt;
}

void BM_KktFirstFactorSolve(benchmark::State& st) {
  const KktMatrix& kkt = st.range(0) == 0 ? footstepKkt() : offlineKkt();
  std::vector<double> rhs(kkt.n);
  const long before = SparseLdlt::analysesOnThisThread();
  long factorReals = 0;
  int fronts = 0;
  for (auto _ : st) {
    SparseLdlt::forgetAnalysesOnThisThread();
    SparseLdlt ldlt;
    ldlt.analyse(kkt.n, kkt.rows, kkt.cols);
    ldlt.factorize(kkt.values, 1e-8);
    for (int i = 0; i < kkt.n; ++i) rhs[i] = std::sin(1.0 + i);
    ldlt.solve(rhs.data());
    benchmark::DoNotOptimize(rhs.data());
    factorReals = ldlt.factorEntries(), fronts = ldlt.fronts();
  }
  st.counters["analyses"] =
      benchmark::Counter(static_cast<double>(SparseLdlt::analysesOnThisThread() - before), benchmark::Counter::kAvgIterations);
  st.counters["factor_reals"] = static_cast<double>(factorReals);
  st.counters["fronts"] = fronts;
  st.counters["n"] = kkt.n;
  st.counters["nonzeros"] = static_cast<double>(kkt.values.size());
  st.SetLabel(st.range(0) == 0 ? "footstep MPC" : "offline plan, 500 nodes");
}
BENCHMARK(BM_KktFirstFactorSolve)->Arg(0)->Arg(1)->ArgName("problem")->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
