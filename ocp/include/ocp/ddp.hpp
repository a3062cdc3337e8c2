#pragma once
// A shooting problem and our FDDP solver (Mayne's DDP with Mastalli et al.'s feasibility-driven gaps,
// Gauss–Newton Hessians). All buffers are sized at construction: solve() does not allocate.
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

enum class DdpStatus { Converged, MaxIterations, LineSearchFailed, RegularizationFailed, NotFinite };
const char* toString(DdpStatus s);

struct DdpResult {
  DdpStatus status = DdpStatus::MaxIterations;
  int iterations = 0;   ///< accepted steps
  double cost = 0.0;
  double stop = 0.0;    ///< Σ‖Q_u‖² at the last backward pass
  double gap = 0.0;     ///< max |gap| of the returned trajectory
  bool feasible = false;  ///< gap ≤ gap_tolerance: the trajectory is a rollout of its controls
  /// A plan to use: converged, or out of iterations on a feasible trajectory (the MPC's usual 10-iteration
  /// update). Not one with open gaps, nor a failed line search, regularisation or a non-finite value.
  bool ok() const { return status == DdpStatus::Converged || (status == DdpStatus::MaxIterations && feasible); }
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
};

}  // namespace ocp
