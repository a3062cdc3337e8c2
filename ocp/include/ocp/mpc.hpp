#pragma once
#include <chrono>
#include <string>
#include <vector>

#include "ocp/reference.hpp"
#include "ocp/shooting.hpp"

namespace ocp {

/// What the MPC is given each update (50 Hz). All in the MPC frame: a world-aligned frame of the
/// caller's choice (the controller uses one fixed to the ground under the robot; no absolute position is
/// needed). Contacts and their phase come from the GaitSchedule passed along.
struct MpcInput {
  Vector12 x0 = Vector12::Zero();          ///< CoM state [p, rpy, v, ω]
  FootVectors feet = zeroFeet();       ///< current foot positions; feet in stance at node 0 keep them
  Vector3 velocity = Vector3::Zero();      ///< measured (averaged) horizontal velocity, for the heuristic
  Twist2d reference;                       ///< v* in the base's heading frame
  double height = 0.21;                    ///< reference CoM height (m)
};

/// The MPC's answer.
struct MpcSolution {
  bool ok = false;
  const char* status = "";  ///< the solver's status word (a literal: no allocation)
  const char* start = "";   ///< how it started: "warm", "cold"; Ipopt also "recovery", "seeded"
  int iterations = 0;
  double cost = 0.0;
  double solveSeconds = 0.0;  ///< wall time of the update (logs only: nothing in a simulated run depends on it)
  double modelSeconds = 0.0;  ///< the solver's declared compute time for its iterations (SolveTimeModel)
  FootVectors forces = zeroFeet();                    ///< node 0 (N, MPC frame); zero on swing feet
  std::vector<Contacts> contacts;                          ///< node 0..N
  std::vector<std::array<Vector3, kFeet>> footholds;       ///< node 0..N: heuristic, or optimised (footsteps)
  std::vector<std::array<Vector3, kFeet>> forceTrajectory; ///< node 0..N−1
  std::vector<Vector12> states;                            ///< predicted x_0..x_N
  std::vector<Vector12> reference;                         ///< x*_0..x*_N
};

/// The multiple of 2π to add to the yaw of a previous plan whose state at the current time has yaw
/// `previousYaw`, so that it continues the heading `yaw` of x0 across ±π: warm starts shift by it.
double yawUnwrapOffset(double yaw, double previousYaw);

/// The node data of one MPC update, shared by every transcription: the reference, the heuristic
/// footholds, one NodeSpec per node 0..N, and the feet touching down at each node (k ≥ 1).
struct Horizon {
  std::vector<Vector12> xref;
  std::vector<FootVectors> footholds;
  std::vector<NodeSpec> nodes;
  std::vector<Contacts> touchdown;
};
void planHorizon(const CentroidalFormulation& f, const MpcInput& input, const GaitSchedule& gait, Horizon& h);
/// The node specs and touchdowns of h from its reference and footholds (nodes 0..xref.size() − 1).
void completeHorizon(const CentroidalFormulation& f, const GaitSchedule& gait, Horizon& h);

/// A centroidal MPC, whatever its solver: the controller swaps implementations by name.
class CentroidalMpc {
 public:
  virtual ~CentroidalMpc() = default;
  virtual const MpcSolution& update(const MpcInput& input, const GaitSchedule& gait) = 0;
  virtual void reset() = 0;  ///< forget the warm start
  virtual std::string name() const = 0;
  /// Start the next update from `plan` (another solver's plan of the same update: IpoptMpc::seed); a
  /// solver that cannot use it ignores it.
  virtual void seed(const MpcSolution& plan) { (void)plan; }
};

/// The constrained DDP's guards against a diverging solve: a warm rollout of the shifted guess through
/// the shifted gains that strays from it by more than kRolloutDrift beyond its start's offset (in any
/// state coordinate: m, rad, m/s, rad/s) is not used; an iterate whose rows are violated by more than kDivergedViolation (N or m²: no
/// plan of a 2.5 kg robot) is DdpStatus::Diverged, not a plan.
inline constexpr double kRolloutDrift = 1.0;
inline constexpr double kDivergedViolation = 1e3;

/// The paper's MPC: the penalty form of the OCP solved by our FDDP, warm-started from the previous
/// solution shifted by one node (states, forces, step lengths); only the node data are rebuilt each update.
/// With AlDdpSettings, the constrained DDP ("al-ddp"): the same shooting problem without penalties, its
/// rows held by the augmented Lagrangian of AlDdpSettings, multipliers shifted with the states.
class DdpMpc final : public CentroidalMpc {
 public:
  DdpMpc(const CentroidalFormulation& formulation, const DdpSettings& settings);
  /// The constrained DDP; `settings`: its FDDP's line search, regularisation and gap tolerance.
  DdpMpc(const CentroidalFormulation& formulation, const DdpSettings& settings, const AlDdpSettings& constrained,
         SolveClock clock = SolveClock::Model);
  const MpcSolution& update(const MpcInput& input, const GaitSchedule& gait) override;
  void reset() override { hasPrevious_ = false; }
  std::string name() const override { return variantName(f_.variant()) + (constrained_ ? "-al-ddp" : "-ddp"); }
  const FddpSolver& solver() const { return solver_; }
  const DdpResult& lastResult() const { return result_; }
  /// The constrained DDP's multipliers of running node k (N: the terminal node) and penalties, as left by
  /// the last update (after its final multiplier update).
  const NodeMultipliers& multipliers(int k) const { return multipliers_[k]; }
  const AlPenalty& penalty() const { return rho_; }

 private:
  void build(const MpcInput& input, const GaitSchedule& gait);
  void guess();
  void closeGaps(bool cold);
  void store();
  DdpResult solveConstrained(bool cold, std::chrono::steady_clock::time_point start);
  // the rows' violation |max(g, −λ/ρ)| by family and (update) λ ← min(cap, max(0, λ + ρ g));
  // `violated`: a row has g > tolerance; `belowCap`: such a row's updated multiplier is below its cap
  struct FamilyViolation {
    double worst = 0.0;
    bool violated = false, belowCap = false;
  };
  struct Violation {
    FamilyViolation friction, kinematic, height;
  };
  Violation violation(bool update);

  const CentroidalFormulation& f_;
  DdpSettings settings_;
  int N_;
  std::vector<CentroidalRunningModel> running_;
  std::vector<StepModel> steps_;  // steps_[k]: the step node before running node k (if stepPos_[k] ≥ 0)
  CentroidalTerminalModel terminal_;
  std::vector<const ActionModel*> sequence_;
  std::vector<int> runningPos_, stepPos_;  // position in the sequence of running node k / its step node
  FddpSolver solver_;
  StateVector x0_;
  Horizon horizon_;
  // previous solution, by running-node time: state entering node k, its control, its step length
  std::vector<StateVector> prevX_, prevPreStepX_;
  std::vector<ControlVector> prevU_, prevStepU_;
  std::vector<bool> prevStep_;
  bool hasPrevious_ = false;
  DdpResult result_;
  MpcSolution solution_;
  // the constrained DDP
  bool constrained_ = false;
  AlDdpSettings al_;
  SolveClock clock_ = SolveClock::Model;
  std::vector<NodeMultipliers> multipliers_, prevMultipliers_;  // running nodes 0..N−1, terminal N
  std::vector<MatrixUX> prevK_, prevStepK_, gains_;  // feedback gains by time (running, step nodes); by sequence position
  std::vector<StateVector> guessXs_;  // the shifted guess, kept while it is rolled out through the gains
  std::vector<ControlVector> guessUs_;
  std::vector<Contacts> prevContacts_, prevTouchdown_;  // the feet of the previous update's nodes, by time
  AlPenalty rho_;
  AlPenalty lastViolation_;  // of the last outer iteration (carried across updates)
  struct {
    bool friction = false, kinematic = false, height = false;
  } grew_;  // ρ grew in this update
};

/// The largest violation of the friction pyramid and f_z bounds by the forces of a solution (N), of
/// the kinematic limit by its states and footholds (m², nodes 1..N), and of the height bound (m, nodes 1..N).
double frictionViolation(const CentroidalFormulation& f, const MpcSolution& s);
double kinematicViolation(const CentroidalFormulation& f, const MpcSolution& s);
double heightViolation(const CentroidalFormulation& f, const MpcSolution& s);
/// An ok plan with no violation: what the controller starts Ipopt from (IpoptMpc::seed).
inline bool meetsHardConstraints(const CentroidalFormulation& f, const MpcSolution& s) {
  return s.ok && frictionViolation(f, s) <= 0.0 && kinematicViolation(f, s) <= 0.0 && heightViolation(f, s) <= 0.0;
}

}  // namespace ocp
