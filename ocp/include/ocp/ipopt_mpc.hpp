#pragma once
// The project's contribution over the paper: the same OCP as a sparse NLP with HARD constraints,
// solved by Ipopt with exact sparse derivatives, warm-started inside the 50 Hz MPC.
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "ocp/mpc.hpp"

namespace ocp {

/// MUMPS is not thread-safe: with linear_solver "mumps", every Ipopt solve in the process, and the
/// destruction of every Ipopt application, holds this lock. Our "ldlt" (the default) needs none.
std::mutex& ipoptMutex();

/// The readings of Ipopt's task-timer clocks (Ipopt::CpuTime, Ipopt::SysTime) on this thread. Ipopt 3.11
/// reads both at every timed task's start and end; ours (ocp/src/ipopt_timers.cpp) make no system call:
/// CpuTime is the monotonic clock (Ipopt's CPU-time statistics are elapsed time), SysTime 0.
long ipoptTimerReadingsOnThisThread();

/// Ipopt's options by Ipopt's own names (values as text: each is applied as an integer, a number or
/// a string, whichever Ipopt accepts; an option Ipopt rejects is an error naming it).
struct IpoptSettings {
  /// s per warm-started update (Ipopt 3.11 has no deadline of its own); 0: none. On the model clock it
  /// is an iteration budget, timeModel.iterationsWithin(deadline); on the wall clock, a time limit. The
  /// MPC period: the controller caps it at its mpc_budget (less the DDP's time when that is solved first).
  double deadline = 0.02;
  /// s for a cold start (the first update, or after a failure), likewise; 0: none. Longer than
  /// `deadline`, so that a cold start can finish and seed the warm starts (the caller may still reject
  /// the late plan and use its fallback meanwhile).
  double coldDeadline = 0.1;
  /// Declared compute time of an update: the footstep MPC's measured cost in the closed loop on the reference machine
  /// (setup: the function evaluations and the first factorisation; then each iteration).
  SolveTimeModel timeModel{1.0e-3, 0.9e-3};
  /// "elastic" (the MPC default): every kinematic row ‖sh − r‖² ≤ d_lim² gets a slack s ≥ 0 with
  /// elastic_weight × s in the objective, so that a limit the data make unreachable (a foot in stance
  /// too far from where the base can be) gives the least-violating plan instead of "infeasible", and the
  /// hard-constrained plan whenever one exists (elastic_weight is above the rows' multipliers). The
  /// friction pyramid stays exact (variable bounds), and the f_z bounds need no slack: with the CoM free to
  /// fall they never make the problem infeasible. Where the height bound holds
  /// (CentroidalFormulation::heightBounded) its rows get slacks too, weighted heightElasticWeight: a CoM
  /// measured below the bound cannot make a plan infeasible.
  /// "hard": no slack, for studies.
  std::string constraints = "elastic";
  double elasticWeight = 1e4;  ///< ρ, objective units per m² of kinematic violation
  /// ρ_h of the height rows' slacks, objective units per m: above what the kinematic slacks gain from a
  /// crouch (ρ Σᵢ 2 (shᵢ − rᵢ)_z: 8e3 per m on two stance feet, 1.6e4 on four), so that a least-violating
  /// plan does not crouch; no larger, as Ipopt scales its objective by the largest gradient entry.
  double heightElasticWeight = 2e4;
  bool warmStart = true;    ///< start from the previous solution shifted, primal and dual
  double seedMuInit = 1e-7;  ///< the barrier a seeded start begins with (IpoptMpc::seed)
  /// A solve stopped by its deadline whose last iterate violates no constraint by more than this (Ipopt's
  /// inf_pr: dynamics defects in m, rad, m/s, rad/s; f_z bounds in N; kinematic rows in m²) is a plan:
  /// feasible, if not yet optimal (status "feasible-at-deadline"); 0: never. Either way the stopped
  /// iterate seeds the next warm start. (1e-4, 0.2 mm at d_lim, is the least-violation profile's:
  /// docs/ipopt.md.)
  double feasibleAtDeadline = 1e-6;
  /// A warm start raises an elastic slack that its shift left below its row's value, its duals kept (the
  /// least-violation profile: at an unreachable limit the solves at each touchdown fell from 25–30
  /// iterations to 12).
  bool liftWarmSlacks = false;
  /// A recovery start may follow a plan that used its elastic slacks. Off by default: without the height
  /// bound such recovered plans crouch (the least-violation profile turns both on).
  bool recoverAfterLeastViolation = false;
  std::map<std::string, std::string> options = {
      {"tol", "1e-6"}, {"max_iter", "100"}, {"mu_strategy", "monotone"}, {"hessian_approximation", "exact"},
      {"linear_solver", "ldlt"}, {"print_level", "0"}, {"sb", "yes"},
      {"mumps_mem_percent", "10"}, {"mumps_pivot_order", "0"}, {"fast_step_computation", "yes"},
      {"ma27_la_init_factor", "1.5"}, {"ma27_liw_init_factor", "1.5"}};
  /// Applied on top of `options` for warm-started solves: the recipe that makes interior-point warm starts pay.
  std::map<std::string, std::string> warmOptions = {
      {"warm_start_init_point", "yes"}, {"mu_init", "1e-7"},
      {"warm_start_bound_push", "1e-9"}, {"warm_start_bound_frac", "1e-9"},
      {"warm_start_slack_bound_push", "1e-9"}, {"warm_start_slack_bound_frac", "1e-9"},
      {"warm_start_mult_bound_push", "1e-9"}};
  /// A recovery start: a warm start after a disturbance, where the previous plan's active set is likely
  /// wrong (a push, a foot landing early or late). Taken when the measured x0 is off the previous plan's
  /// state at this time by more than `recovery_deviation` in the base's linear velocity (∞-norm, m/s;
  /// 0: never), unless that plan used its elastic slacks and recoverAfterLeastViolation is off.
  /// `recovery_options` are then applied on top of `warm_options`: a larger barrier and bound pushes,
  /// which let the iterate leave the old active set instead of crawling along its boundary. Their keys
  /// must be keys of `warm_options` (so that the next warm start sets them back). 0.05 m/s: chosen on the
  /// pushes of the hybrid-push-tuning sweep (docs/controller.md, docs/perf-notes.md).
  double recoveryDeviation = 0.05;
  std::map<std::string, std::string> recoveryOptions = {
      {"mu_init", "1e-4"},
      {"warm_start_bound_push", "1e-4"}, {"warm_start_bound_frac", "1e-4"},
      {"warm_start_slack_bound_push", "1e-4"}, {"warm_start_slack_bound_frac", "1e-4"},
      {"warm_start_mult_bound_push", "1e-4"}};
  /// Applied on top of `options` for cold starts: they too start from our point with our duals (an
  /// inactive elastic row's slack multiplier ρ, where Ipopt's own initialisation would put 1), at the
  /// barrier `options.mu_init` (0.1 if unset) with Ipopt's default warm-start pushes. (The application
  /// keeps its options between solves: a key set here and not in `warmOptions` stays set for the warm
  /// starts that follow, and the reverse.)
  std::map<std::string, std::string> coldOptions = {
      {"warm_start_init_point", "yes"},
      {"warm_start_bound_push", "1e-3"}, {"warm_start_bound_frac", "1e-3"},
      {"warm_start_slack_bound_push", "1e-3"}, {"warm_start_slack_bound_frac", "1e-3"},
      {"warm_start_mult_bound_push", "1e-3"}};

  template <class V>
  void fields(V& v) {
    v("deadline", deadline);
    v("cold_deadline", coldDeadline);
    v("time_model", timeModel);
    v("constraints", constraints);
    v("elastic_weight", elasticWeight);
    v("height_elastic_weight", heightElasticWeight);
    v("warm_start", warmStart);
    v("seed_mu_init", seedMuInit);
    v("feasible_at_deadline", feasibleAtDeadline);
    v("lift_warm_slacks", liftWarmSlacks);
    v("recover_after_least_violation", recoverAfterLeastViolation);
    v("options", options);
    v("warm_options", warmOptions);
    v("recovery_deviation", recoveryDeviation);
    v("recovery_options", recoveryOptions);
    v("cold_options", coldOptions);
  }
  void validate() const {
    robot::config::require(deadline >= 0.0 && deadline <= 3600.0, "deadline", deadline, "in [0, 3600] s");
    robot::config::require(coldDeadline >= 0.0 && coldDeadline <= 3600.0, "cold_deadline", coldDeadline, "in [0, 3600] s");
    robot::config::require(constraints == "elastic" || constraints == "hard", "constraints", constraints,
                           "'elastic' or 'hard'");
    robot::config::require(elasticWeight > 0.0 && elasticWeight <= 1e12, "elastic_weight", elasticWeight, "in (0, 1e12]");
    robot::config::require(heightElasticWeight > 0.0 && heightElasticWeight <= 1e12, "height_elastic_weight",
                           heightElasticWeight, "in (0, 1e12]");
    const auto solver = options.find("linear_solver");
    // (required: without it Ipopt would pick its own, and the lock below could not know it is MUMPS)
    robot::config::require(solver != options.end() && (solver->second == "ldlt" || solver->second == "mumps"),
                           "options.linear_solver", solver == options.end() ? "(removed)" : solver->second,
                           "'ldlt' (ours, the default) or 'mumps' (Ipopt's, the reference)");
    robot::config::require(seedMuInit > 0.0 && seedMuInit <= 1.0, "seed_mu_init", seedMuInit, "in (0, 1]");
    robot::config::require(feasibleAtDeadline >= 0.0 && feasibleAtDeadline <= 1.0, "feasible_at_deadline",
                           feasibleAtDeadline, "in [0, 1]");
    robot::config::require(recoveryDeviation >= 0.0 && recoveryDeviation <= 100.0, "recovery_deviation",
                           recoveryDeviation, "in [0, 100] m/s");
    for (const auto& [key, value] : recoveryOptions) {
      robot::config::require(warmOptions.count(key) > 0, "recovery_options." + key, value,
                             "a key of warm_options (the next warm start sets it back)");
    }
  }
};

/// The transcription (direct multiple shooting): variables x_1..x_N (x_0 is the fixed estimate), the
/// forces of stance feet only, and in the footstep variant one foothold (x, y) per touchdown in the
/// horizon; constraints x_{k+1} = f(x_k, f_k) (eq. 16), the friction pyramid |f_x|, |f_y| ≤ μ f_z with
/// f_min ≤ f_z ≤ f_max (variable bounds), and ‖sh − r‖² ≤ d_lim² for stance feet at nodes 1..N (elastic:
/// ≤ d_lim² + s, s ≥ 0, ρ s in the objective); the
/// objective keeps ℓ_x, ℓ_f and ℓ_r. Exact Jacobian and Hessian of the Lagrangian from the formulation,
/// sparsity probed from it once per node shape.
///
/// The clock decides what the deadlines mean: SolveClock::Model (simulation, tests, benchmarks) turns
/// them into iteration budgets, so that a solve's outcome never depends on the machine's load;
/// SolveClock::Wall (real-time runs) stops Ipopt when the wall-clock deadline passes.
class IpoptMpc final : public CentroidalMpc {
 public:
  IpoptMpc(const CentroidalFormulation& formulation, const IpoptSettings& settings, SolveClock clock = SolveClock::Model);
  ~IpoptMpc() override;
  const MpcSolution& update(const MpcInput& input, const GaitSchedule& gait) override;
  void reset() override;
  std::string name() const override { return variantName(formulation_.variant()) + "-ipopt"; }
  /// The starting point of the next update, in place of its own (the previous solution shifted, or the
  /// reference): a plan of that same update (input and gait) by another solver, such as the DDP plan
  /// the controller's fallback chain solves on every update. Its states, footholds and forces (as the
  /// pyramid's ray weights, kept interior) start the solve with the barrier at `seed_mu_init`, central
  /// bound multipliers and zero constraint multipliers, under the cold deadline. A plan that meets every
  /// hard constraint is close to Ipopt's optimum and consistent with x0: ~2 iterations instead of the
  /// warm start's ~3 (the reference's 13–17); one that violates them can cost more than the reference.
  /// Used by the next update only. Throws std::invalid_argument for a plan of another horizon.
  void seed(const MpcSolution& plan) override;
  /// Ipopt's final barrier parameter of the last solve.
  double lastMu() const;
  /// Where the last solve's time went, by Ipopt's own timers (wall-clock s): the whole algorithm, the
  /// KKT systems (Ipopt's assembly of the augmented matrix and the linear solver), their symbolic
  /// analysis, numeric factorisation and back-solves.
  struct Timing {
    double total = 0.0, kkt = 0.0, analysis = 0.0, factorisation = 0.0, backsolve = 0.0;
  };
  Timing lastTiming() const;

  /// Runs Ipopt's own derivative checker (second order) on the problem of this update instead of
  /// solving it; returns its report. For tests.
  std::string checkDerivatives(const MpcInput& input, const GaitSchedule& gait);

 private:
  struct Impl;
  const CentroidalFormulation& formulation_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ocp
