#pragma once
// A shooting problem and our FDDP solver (Mayne's DDP with Mastalli et al.'s feasibility-driven gaps,
// Gauss–Newton Hessians). All buffers are sized at construction: solve() does not allocate.
#include <chrono>
#include <vector>

#include <Eigen/Cholesky>

#include "robot/config.hpp"
#include "ocp/config.hpp"
#include "ocp/types.hpp"

namespace ocp {

/// Values and derivatives of one node, filled by its ActionModel.
struct ActionData {
  StateVector next;   ///< f(x, u)
  double cost = 0.0;  ///< ℓ(x, u)
  MatrixXX Fx;
  MatrixXU Fu;
  StateVector Lx;
  ControlVector Lu;
  MatrixXX Lxx;
  MatrixUX Lux;
  MatrixUU Luu;
  void resize(int nx, int nu);
};

/// One node of a shooting problem: x⁺ = f(x, u), ℓ(x, u), and their first derivatives and (Gauss–Newton)
/// second derivatives. A terminal node has nu = 0 and only a cost.
class ActionModel {
 public:
  virtual ~ActionModel() = default;
  virtual int nx() const = 0;
  virtual int nu() const = 0;
  /// next and cost at (x, u).
  virtual void calc(ActionData& d, const Eigen::Ref<const StateVector>& x, const Eigen::Ref<const ControlVector>& u) const = 0;
  /// Every derivative at (x, u) (calc has been called at the same point).
  virtual void calcDiff(ActionData& d, const Eigen::Ref<const StateVector>& x,
                        const Eigen::Ref<const ControlVector>& u) const = 0;
  /// The backward pass's products for a symmetric V: W = V Fx, FxᵀVFx, FuᵀVFx, FuᵀVFu. Dense here; a
  /// model whose Fx, Fu have structure (the centroidal dynamics) overrides it.
  virtual void valueProducts(const ActionData& d, const MatrixXX& V, MatrixXX& W, MatrixXX& FxVFx, MatrixUX& FuVFx,
                             MatrixUU& FuVFu) const;
};

struct DdpSettings {
  int maxIterations = 10;        ///< per solve (the paper's MPC: 10)
  double stopTolerance = 1e-9;   ///< on Σ‖Q_u‖² (a KKT stationarity residual), with the gaps closed
  double gapTolerance = 1e-9;    ///< max |gap| for "feasible"
  /// Q_uu + μI: μ starts at 0 (the exact Newton step, so an LQ problem is solved exactly), jumps to
  /// regularizationMin when a factorisation fails and is multiplied by the factor on each failure.
  double regularizationMin = 1e-9, regularizationMax = 1e9, regularizationFactor = 10.0;
  double acceptStep = 0.1;       ///< Armijo: actual ≥ acceptStep × expected decrease
  double minStep = 1.0 / 1024.0; ///< smallest line-search step
  SolveTimeModel timeModel{2.5e-4, 4e-5};  ///< declared compute time of an MPC update (s)

  template <class V>
  void fields(V& v) {
    v("max_iterations", maxIterations);
    v("stop_tolerance", stopTolerance);
    v("gap_tolerance", gapTolerance);
    v("regularization_min", regularizationMin);
    v("regularization_max", regularizationMax);
    v("regularization_factor", regularizationFactor);
    v("accept_step", acceptStep);
    v("min_step", minStep);
    v("time_model", timeModel);
  }
  void validate() const {
    using robot::config::require;
    require(maxIterations >= 0 && maxIterations <= 10000, "max_iterations", maxIterations, "in [0, 10000]");
    require(stopTolerance >= 0.0, "stop_tolerance", stopTolerance, ">= 0");
    require(regularizationMin > 0.0 && regularizationMin < regularizationMax, "regularization_min", regularizationMin,
            "> 0 and below regularization_max");
    require(regularizationFactor > 1.0, "regularization_factor", regularizationFactor, "> 1");
    require(acceptStep > 0.0 && acceptStep < 1.0, "accept_step", acceptStep, "in (0, 1)");
    require(minStep > 0.0 && minStep <= 1.0, "min_step", minStep, "in (0, 1]");
  }
};

/// Penalty parameters ρ of the augmented-Lagrangian terms, one per row family (their units differ).
struct AlPenalty {
  double friction = 1.0;   ///< friction rows (N): objective units per N²
  double kinematic = 1.0;  ///< kinematic rows (m²): objective units per m⁴
  double height = 1.0;     ///< height rows (m): objective units per m²
  template <class V>
  void fields(V& v) {
    v("friction", friction);
    v("kinematic", kinematic);
    v("height", height);
  }
  void validate() const {
    require(std::isfinite(friction) && friction > 0.0, "friction", friction, "> 0 and finite");
    require(std::isfinite(kinematic) && kinematic > 0.0, "kinematic", kinematic, "> 0 and finite");
    require(std::isfinite(height) && height > 0.0, "height", height, "> 0 and finite");
  }
};

/// The constrained DDP (solver "al-ddp"): the friction pyramid, the f_z bounds and the kinematic limit
/// as inequality rows g ≤ 0 held by an augmented Lagrangian (Powell–Hestenes–Rockafellar) over the
/// penalty-free formulation. Outer iterations: FDDP on the cost plus ψ(g; λ, ρ) until stationary, then
/// the multipliers λ ← min(λ_max, max(0, λ + ρ g)) and, in a row family whose violation did not shrink
/// by `progress`, ρ ← min(ρ_max, growth ρ). (The multipliers move after a stationary inner solve only:
/// moved on an unfinished one, they overshoot, and within a 10-iteration budget the plans violated the
/// rows by up to 7 N where the penalty DDP's did by 9e-3 N; docs/al-ddp.md.) Stops when the FDDP step is
/// stationary (Σ‖Q_u‖² ≤ stationarity_tolerance, gaps closed) and every row meets
/// |max(g, −λ/ρ)| ≤ violation_tolerance (feasibility and complementarity). The caps λ_max make an
/// unreachable row an exact ℓ1 penalty of weight λ_max, the way Ipopt's elastic slacks do: the plan is
/// then the least-violating one (status "least-violation"). Multipliers, penalties and feedback gains
/// are warm-started across MPC updates, shifted one node like the states (ρ decays by one growth factor
/// per update in a family where it did not grow, not below ρ_init). The line search, regularisation and
/// gap tolerance are the FDDP's (DdpSettings).
struct AlDdpSettings {
  /// Iterations per warm update, all outer iterations together. An iteration is one FDDP backward pass
  /// with its derivatives and line search (a step, the test that stops a solve, or a retry at a
  /// larger regularisation): what the time is spent on. (The penalty DDP counts accepted steps.)
  int maxIterations = 10;
  int coldMaxIterations = 50;  ///< the same for a cold start (the first update)
  /// s per warm / cold update (0: none): on the model clock an iteration budget
  /// (timeModel.iterationsWithin), on the wall clock a time limit; capped by the controller at mpc_budget.
  double deadline = 0.02, coldDeadline = 0.1;
  SolveTimeModel timeModel{2.5e-4, 5e-5};  ///< declared compute time (s): the footstep MPC on the reference machine
  double stationarityTolerance = 1e-9;     ///< on Σ‖Q_u‖² of the augmented problem
  /// The inner solves' tolerance on Σ‖Q_u‖² at the first outer iteration, ×0.1 at each one after it
  /// (not below stationarity_tolerance): the multipliers move once the inner solve is that stationary.
  double innerTolerance = 1e-4;
  double violationTolerance = 1e-7;        ///< on |max(g, −λ/ρ)| per row (N for friction, m² for kinematic rows)
  AlPenalty penaltyInit{10.0, 1e2, 1e3};   ///< ρ at a cold start
  /// ρ_max: larger ones leave the inner Newton steps badly scaled (the line search then stalls)
  AlPenalty penaltyMax{1e4, 1e4, 1e6};
  double penaltyGrowth = 10.0;
  double progress = 0.25;                  ///< the violation a family must reach relative to its last outer iteration
  /// λ_max: above every multiplier of a reachable row (objective units per N, per m², per m). The
  /// kinematic and height caps equal Ipopt's elastic_weight and height_elastic_weight, so both give the
  /// same least-violating plan's ℓ1 weights; the friction rows, exact in Ipopt's elastic mode, get a cap
  /// no plan reaches (a least-violating plan leans on them with multipliers far above their usual ones).
  AlPenalty multiplierMax{1e8, 1e4, 2e4};

  template <class V>
  void fields(V& v) {
    v("max_iterations", maxIterations);
    v("cold_max_iterations", coldMaxIterations);
    v("deadline", deadline);
    v("cold_deadline", coldDeadline);
    v("time_model", timeModel);
    v("stationarity_tolerance", stationarityTolerance);
    v("violation_tolerance", violationTolerance);
    v("inner_tolerance", innerTolerance);
    v("penalty_init", penaltyInit);
    v("penalty_max", penaltyMax);
    v("penalty_growth", penaltyGrowth);
    v("progress", progress);
    v("multiplier_max", multiplierMax);
  }
  void validate() const {
    using robot::config::require;
    require(maxIterations >= 2 && maxIterations <= 10000, "max_iterations", maxIterations, "in [2, 10000]");
    require(coldMaxIterations >= 2 && coldMaxIterations <= 10000, "cold_max_iterations", coldMaxIterations, "in [2, 10000]");
    require(deadline >= 0.0 && deadline <= 3600.0, "deadline", deadline, "in [0, 3600] s");
    require(coldDeadline >= 0.0 && coldDeadline <= 3600.0, "cold_deadline", coldDeadline, "in [0, 3600] s");
    require(stationarityTolerance > 0.0 && stationarityTolerance < 1.0, "stationarity_tolerance", stationarityTolerance,
            "in (0, 1)");
    require(violationTolerance > 0.0 && violationTolerance < 1.0, "violation_tolerance", violationTolerance, "in (0, 1)");
    require(innerTolerance >= stationarityTolerance && innerTolerance < 1e6, "inner_tolerance", innerTolerance,
            ">= stationarity_tolerance and below 1e6");
    require(penaltyGrowth > 1.0 && penaltyGrowth <= 1e6, "penalty_growth", penaltyGrowth, "in (1, 1e6]");
    require(progress > 0.0 && progress < 1.0, "progress", progress, "in (0, 1)");
    require(penaltyMax.friction >= penaltyInit.friction, "penalty_max.friction", penaltyMax.friction,
            ">= penalty_init.friction");
    require(penaltyMax.kinematic >= penaltyInit.kinematic, "penalty_max.kinematic", penaltyMax.kinematic,
            ">= penalty_init.kinematic");
    require(penaltyMax.height >= penaltyInit.height, "penalty_max.height", penaltyMax.height, ">= penalty_init.height");
  }
};

/// Diverged: the constrained DDP's iterate violates its rows by more than kDivergedViolation (finite, but
/// no plan).
enum class DdpStatus { Converged, MaxIterations, LineSearchFailed, RegularizationFailed, NotFinite, LeastViolation, Diverged };
const char* toString(DdpStatus s);

struct DdpResult {
  DdpStatus status = DdpStatus::MaxIterations;
  int iterations = 0;   ///< accepted steps
  int backwardPasses = 0;  ///< derivatives and backward passes computed (each step's, the final test's, retries)
  double cost = 0.0;
  double stop = 0.0;    ///< Σ‖Q_u‖² at the last backward pass
  double gap = 0.0;     ///< max |gap| of the returned trajectory
  bool feasible = false;  ///< gap ≤ gap_tolerance: the trajectory is a rollout of its controls
  double violation = 0.0; ///< constrained DDP: the largest |max(g, −λ/ρ)| of its rows (N or m²)
  int outerIterations = 0;  ///< constrained DDP: multiplier updates
  /// A plan to use: converged (the constrained DDP: also to the least-violating plan), or out of iterations
  /// on a feasible trajectory (the MPC's usual 10-iteration update; the constrained DDP's violation is
  /// reported). Not one with open gaps, nor a failed line search, regularisation or a non-finite value.
  bool ok() const {
    return status == DdpStatus::Converged || status == DdpStatus::LeastViolation ||
           (status == DdpStatus::MaxIterations && feasible);
  }
};

/// FDDP over up to `capacity` running nodes. The guess (xs, us) may be infeasible (xs[0] ≠ x0, or
/// xs[k+1] ≠ f(xs[k], us[k])): the gaps are carried through the backward pass and closed by the forward
/// rollout; from a feasible iterate each step is an Armijo line search on the cost.
class FddpSolver {
 public:
  explicit FddpSolver(int capacity);

  /// The problem: x0, the running nodes (pointers kept, not owned) and the terminal node. The guess
  /// buffers xs() and us() are resized to match (no allocation within the capacity).
  void setProblem(const Eigen::Ref<const StateVector>& x0, const std::vector<const ActionModel*>& running,
                  const ActionModel& terminal);
  DdpResult solve(const DdpSettings& settings);
  /// Makes the guess a rollout from x0: u_k ← u_k + K_k (x_k − x̄_k) along the new states x_k (x̄_k: the
  /// guess's), x_{k+1} = f(x_k, u_k). `gains`: one per node, by sequence position (a gain whose size does
  /// not match its node's counts as zero). The solve then starts feasible, on its Armijo line search.
  void closeGaps(const std::vector<MatrixUX>& gains);
  /// A wall-clock limit for the solves that follow (checked before each step; max(): none).
  void setDeadline(std::chrono::steady_clock::time_point deadline) { deadline_ = deadline; }
  /// At most this many backward passes (regularisation retries included) per solve; 0: no limit. A
  /// solve out of them stops on its current iterate with status MaxIterations.
  void setPassLimit(int passes) { passLimit_ = passes; }

  int nodes() const { return static_cast<int>(running_.size()); }
  std::vector<StateVector>& xs() { return xs_; }     ///< nodes() + 1 states: the guess in, the solution out
  std::vector<ControlVector>& us() { return us_; }   ///< nodes() controls
  const std::vector<StateVector>& xs() const { return xs_; }
  const std::vector<ControlVector>& us() const { return us_; }
  const std::vector<MatrixUX>& gains() const { return K_; }
  double regularization() const { return reg_; }

 private:
  double rollout();                     // calc at (xs, us), gaps; returns the total cost
  void derivatives();                   // calcDiff at (xs, us)
  bool backwardPass(double& stop, double& d1, double& d2);
  double forwardPass(double alpha);     // into xsTry_, usTry_; returns the cost (inf if not finite)

  int capacity_;
  StateVector x0_;
  std::vector<const ActionModel*> running_;
  const ActionModel* terminal_ = nullptr;
  std::vector<ActionData> data_, dataTry_;
  std::vector<StateVector> xs_, xsTry_, gaps_, Vx_;
  std::vector<ControlVector> us_, usTry_, k_, Qu_;
  std::vector<MatrixXX> Vxx_;
  std::vector<MatrixUX> K_;
  std::vector<MatrixUU> Quu_;
  Eigen::LLT<MatrixUU> llt_;
  double reg_ = 0.0;
  std::chrono::steady_clock::time_point deadline_ = std::chrono::steady_clock::time_point::max();
  int passLimit_ = 0;
};

}  // namespace ocp
