#pragma once
// The Ipopt transcription of one horizon (internal to ocp/; see ocp/ipopt_mpc.hpp for the maths).
#include <coin/IpTNLP.hpp>

#include <chrono>
#include <cstdint>
#include <vector>

#include "ocp/ipopt_mpc.hpp"

namespace ocp {

/// Forces as non-negative weights of the friction pyramid's 4 edges: f = G w, G = [(±μ, ±μ, 1)], w ≥ 0 —
/// exactly the pyramid |f_x|, |f_y| ≤ μ f_z, as variable bounds instead of 4 inequality rows with slacks.
inline constexpr int kRays = 4;

class CentroidalNlp final : public Ipopt::TNLP {
 public:
  /// `settings.constraints == "elastic"`: every kinematic row gets a slack s ≥ 0, ‖sh − r‖² − d_lim² ≤ s,
  /// with ρ s added to the objective (ρ = settings.elasticWeight, per m²). With ρ above the rows'
  /// multipliers the plan is the hard-constrained one whenever that exists, else the least-violating.
  /// The height rows z* − height_drop − p_z ≤ s_h likewise, with ρ_h s_h (ρ_h = settings.heightElasticWeight, per m).
  CentroidalNlp(const CentroidalFormulation& f, const IpoptSettings& settings)
      : f_(f), elastic_(settings.constraints == "elastic"), elasticWeight_(settings.elasticWeight),
        heightElasticWeight_(settings.heightElasticWeight) {}

  /// Lays out the variables and constraints of this horizon and probes their sparsity. `feet`: where
  /// the feet in stance at node 0 stand (their footholds are fixed).
  void setup(const Vector12& x0, const Horizon& horizon, const FootVectors& feet);

  // ---- layout, by role (−1: not a variable / not a constraint) ----
  int nodes() const { return static_cast<int>(nodes_.size()) - 1; }
  int varX(int k) const { return nodes_[k].x; }
  int varU(int k) const { return nodes_[k].u; }
  int varFoothold(int k, int foot) const { return nodes_[k].rNew[foot]; }  ///< pair created at touchdown node k
  int rowDynamics(int k) const { return nodes_[k].dyn; }
  int rowForce(int k) const { return nodes_[k].fric; }  ///< 1 row (f_min ≤ f_z ≤ f_max) per stance foot, foot order
  int rowKinematic(int k) const { return nodes_[k].kin; }  ///< 1 row per stance foot, foot order
  int varSlack(int k) const { return nodes_[k].slack; }    ///< elastic: 1 slack per kinematic row (−1: none)
  int rowHeight(int k) const { return nodes_[k].height; }  ///< the height row, nodes 1..N
  int varHeightSlack(int k) const { return nodes_[k].heightSlack; }  ///< elastic: its slack (−1: none)
  /// The OCP's own cost (ℓ_x, ℓ_f, ℓ_r, without the slacks' penalty) at the primal solution `x`.
  double ocpCost() const { return costAt(x.data()); }
  /// Zeroes the slacks of the starting point (the derivative checker's perturbed point).
  void zeroSlacks();
  /// Elastic: makes the starting point consistent with the kinematic and height rows. Every slack below
  /// its row's value at the primal point (s < ‖sh − r‖² − d_lim², s_h < z* − height_drop − p_z) is raised
  /// to it; with μ > 0 the duals of such a row too, at barrier μ (z_s = μ / s, λ = ρ − z_s: a seed, whose
  /// duals are not its own), with μ = 0 the duals are kept (a warm start's, shifted).
  void liftSlacks(double mu);
  int numVariables() const { return n_; }
  int numConstraints() const { return m_; }

  // ---- the starting point (set before a solve) and the solution (after it) ----
  /// Starting point in (primal and duals: Ipopt takes the duals when warm_start_init_point is set, for
  /// every start of the MPC and the offline plan), solution out.
  std::vector<double> x, zL, zU, lambda;
  double objective = 0.0;
  Ipopt::SolverReturn solverStatus = Ipopt::UNASSIGNED;
  int iterations = 0;
  double finalMu = 0.0;
  double primalInfeasibility = 0.0;  ///< Ipopt's inf_pr (largest constraint violation) at the last iterate
  /// Wall-clock deadline of the running solve (the intermediate callback stops Ipopt past it).
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
  bool deadlineHit = false;

  /// The cold starting point: the reference states, m g / n_c on every stance foot, the heuristic
  /// footholds, small bound multipliers on the forces, zero slacks with an inactive row's bound
  /// multiplier (ρ), zero constraint multipliers.
  void coldStart(const Horizon& horizon);
  /// The primal solution in `x` as a plan: states, footholds, contacts, forces and the reference.
  void readSolution(const Horizon& horizon, MpcSolution& s) const;

  /// The centroidal state x_k (x_0 is the fixed estimate), the force of foot i at node k (G w), the
  /// foothold of foot i at node k, read from a primal vector.
  Vector12 stateAt(const double* z, int k) const;
  Vector3 forceAt(const double* z, int k, int foot) const;
  Vector3 footholdAt(const double* z, int k, int foot) const;

  // ---- Ipopt::TNLP ----
  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac, Ipopt::Index& nnz_h,
                    IndexStyleEnum& style) override;
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* xl, Ipopt::Number* xu, Ipopt::Index m, Ipopt::Number* gl,
                       Ipopt::Number* gu) override;
  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x0, bool init_z, Ipopt::Number* z_L,
                          Ipopt::Number* z_U, Ipopt::Index m, bool init_lambda, Ipopt::Number* lambda0) override;
  bool eval_f(Ipopt::Index n, const Ipopt::Number* z, bool new_x, Ipopt::Number& obj) override;
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* z, bool new_x, Ipopt::Number* grad) override;
  bool eval_g(Ipopt::Index n, const Ipopt::Number* z, bool new_x, Ipopt::Index m, Ipopt::Number* g) override;
  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number* z, bool new_x, Ipopt::Index m, Ipopt::Index nele,
                  Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) override;
  bool eval_h(Ipopt::Index n, const Ipopt::Number* z, bool new_x, Ipopt::Number sigma, Ipopt::Index m,
              const Ipopt::Number* lambda0, bool new_lambda, Ipopt::Index nele, Ipopt::Index* iRow, Ipopt::Index* jCol,
              Ipopt::Number* values) override;
  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n, const Ipopt::Number* z, const Ipopt::Number* z_L,
                         const Ipopt::Number* z_U, Ipopt::Index m, const Ipopt::Number* g, const Ipopt::Number* lambda0,
                         Ipopt::Number obj, const Ipopt::IpoptData* data, Ipopt::IpoptCalculatedQuantities* cq) override;
  bool intermediate_callback(Ipopt::AlgorithmMode mode, Ipopt::Index iter, Ipopt::Number obj, Ipopt::Number inf_pr,
                             Ipopt::Number inf_du, Ipopt::Number mu, Ipopt::Number d_norm, Ipopt::Number reg,
                             Ipopt::Number alpha_du, Ipopt::Number alpha_pr, Ipopt::Index ls_trials,
                             const Ipopt::IpoptData* data, Ipopt::IpoptCalculatedQuantities* cq) override;

 private:
  struct Entry {
    int localRow, localCol, index;  // index: position in the values array (Jacobian) or slot (Hessian)
  };
  struct Node {
    NodeSpec spec;
    bool terminal = false;
    int x = -1, u = -1;                 // first variable of x_k, u_k
    std::array<int, kFeet> rNew{-1, -1, -1, -1};  // foothold pair created at this node
    std::array<int, kFeet> rVar{-1, -1, -1, -1};  // foothold pair in force at this node (stance feet)
    FootVectors rFixed = zeroFeet();    // footholds that are not variables
    int dyn = -1, fric = -1, kin = -1, height = -1;
    int slack = -1, slacks = 0, jacSlack = -1;  // elastic: first slack variable, their number, first Jacobian entry
    int heightSlack = -1, jacHeight = -1;       // elastic: the height row's slack; the row's first Jacobian entry
    int identity = -1;                  // first Jacobian entry of the identity on x_{k+1}
    std::vector<int> localToGlobal;     // local [x_aug (nx), u (nu)] → variable (−1: fixed)
    std::vector<Entry> jacDynamics, jacFriction, jacKinematic, hessian;
    void reset() {  // a default node, keeping the lists' storage
      std::vector<int> l = std::move(localToGlobal);
      std::vector<Entry> d = std::move(jacDynamics), f = std::move(jacFriction), k = std::move(jacKinematic),
                         h = std::move(hessian);
      *this = Node{};
      localToGlobal = std::move(l), jacDynamics = std::move(d), jacFriction = std::move(f);
      jacKinematic = std::move(k), hessian = std::move(h);
      localToGlobal.clear(), jacDynamics.clear(), jacFriction.clear(), jacKinematic.clear(), hessian.clear();
    }
    int nu() const { return terminal ? 0 : spec.nu(); }      // the formulation's control: 3 per stance foot
    int nl() const { return nu() / 3 * kRays; }             // the NLP's force variables: 4 ray weights per stance foot
  };

  double costAt(const double* z) const;  // ℓ_x + ℓ_f + ℓ_r at the primal z
  // local evaluations of node k at the primal z
  void localPoint(const Node& node, const double* z, StateVector& xa, ControlVector& u) const;
  using LocalMatrix = BoundedMatrix<kMaxState + kFeet * kRays, kMaxState + kFeet * kRays>;
  void nodeHessian(const Node& node, const StateVector& xa, const ControlVector& u, double sigma, const double* lam,
                   LocalMatrix& H) const;
  /// The sparsity of this horizon: each node's entries from its shape's local pattern, then their
  /// positions in the Jacobian's values and the Hessian's slots.
  void probeSparsity();
  /// A node's local nonzeros depend only on its shape (which feet stand, which footholds are variables,
  /// which of x, u, the rows and the slacks it has): read off the formulation at a random point with
  /// random multipliers once per shape and kept for the NLP's life.
  struct LocalPattern {
    std::vector<std::pair<int, int>> dynamics, kinematic, hessian;  // (local row, local column)
  };
  std::uint32_t shapeOf(const Node& node) const;
  const LocalPattern& localPattern(const Node& node);
  std::vector<std::pair<std::uint32_t, LocalPattern>> shapes_;
  Eigen::Matrix<double, 3, kRays> rays_;  // G

  const CentroidalFormulation& f_;
  const bool elastic_;
  const double elasticWeight_, heightElasticWeight_;
  Vector12 x0_ = Vector12::Zero();
  std::vector<Node> nodes_;
  int n_ = 0, m_ = 0, nnzJac_ = 0, nnzHess_ = 0;
  std::vector<int> hessRow_, hessCol_;
  // probeSparsity's scratch: per variable, in how many nodes' blocks (up to 2); the Hessian entries of
  // pairs of shared variables, (row, col) key → entry
  std::vector<unsigned char> sharedVariable_;
  std::vector<std::pair<long long, int>> sharedPairs_;
  std::vector<int> nonNegative_;  // the ray weights and, elastic, the slacks (≥ 0)
  // the slack of one elastic row and its weight: the kinematic rows', then the height row's
  template <class F>
  void forEachSlack(const Node& nd, F&& f) const {
    for (int j = 0; j < nd.slacks; ++j) f(nd.slack + j, nd.kin + j, elasticWeight_);
    if (nd.heightSlack >= 0) f(nd.heightSlack, nd.height, heightElasticWeight_);
  }
  LocalMatrix Hlocal_;  // evaluation scratch (bounded: eval_* do not allocate)
};

}  // namespace ocp
