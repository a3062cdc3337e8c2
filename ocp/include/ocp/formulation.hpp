#pragma once
// The centroidal OCP of the paper, written once: dynamics (eq. 16), costs (eq. 18–22) and constraints
// (friction pyramid, f_z bounds, kinematic limit), each with analytic derivatives. Two transcriptions
// read it: the DDP shooting problem (constraints as the paper's penalties) and the Ipopt NLP (hard
// constraints). Neither adds physics of its own.
#include "ocp/config.hpp"

namespace ocp {

/// One running node: what changes from one MPC update to the next. World = the MPC frame (z up).
struct NodeSpec {
  Contacts contacts{};
  FootVectors footholds = zeroFeet();  ///< heuristic r* (linear, nonlinear variants); z = foothold height
  Vector12 xref = Vector12::Zero();        ///< x* = [p, rpy, v, ω]
  Matrix3 inertiaInverse = Matrix3::Identity();  ///< I_W⁻¹ = Rz(ψ*) I⁻¹ Rz(ψ*)ᵀ at the reference yaw ψ*

  int nu() const { return 3 * stanceCount(contacts); }
};

/// A step node (footstep variant): the feet that touch down at the next running node move their
/// footholds, r⁺ = r + Δr (eq. 17). No time passes, no cost of its own.
struct StepSpec {
  Contacts touchdown{};
  int nu() const { return 2 * stanceCount(touchdown); }
};

/// Multiplier estimates λ ≥ 0 of one node's inequality rows (augmented-Lagrangian DDP), by foot so
/// that they shift across MPC updates with the feet: the 6 friction rows of a stance foot (the order of
/// CentroidalFormulation::frictionMatrix) and its kinematic row; the node's height row. Entries of feet
/// without the row are 0.
struct NodeMultipliers {
  std::array<Eigen::Matrix<double, 6, 1>, kFeet> friction{};
  Eigen::Vector4d kinematic = Eigen::Vector4d::Zero();
  double height = 0.0;
  bool stateRows = true;  ///< false at node 0, whose state is the fixed x0 (its kinematic and height rows are constants)
  void setZero() {
    for (auto& f : friction) f.setZero();
    kinematic.setZero();
    height = 0.0;
  }
};

/// The formulation. State x = [p (CoM), rpy, v, ω] (12), and for the footstep variant the footholds
/// [r_FL,x, r_FL,y, …, r_HR,y] (8) appended. Control of a running node: the 3D forces of the stance feet,
/// in foot order (3 nc). Dynamics (semi-implicit Euler of eq. 10 without ω × Iω):
///   v⁺ = v + Δt (Σf/m + g),  ω⁺ = ω + Δt I_W⁻¹ Σ (rᵢ − c) × fᵢ,  p⁺ = p + Δt v⁺,  θ⁺ = θ + Δt ω⁺,
/// with the lever-arm centre c = p* (linear), p (nonlinear, footsteps) and rᵢ = r*ᵢ or the state's rᵢ.
/// Shoulders in the world: shᵢ = p + Rz(ψ) sᵢ (roll and pitch, regulated to zero, are neglected).
class CentroidalFormulation {
 public:
  CentroidalFormulation(const OcpConfig& config, const RobotConstants& robot, Variant variant);

  const OcpConfig& config() const { return config_; }
  const RobotConstants& robot() const { return robot_; }
  Variant variant() const { return variant_; }
  int nx() const { return variant_ == Variant::Footsteps ? 20 : 12; }
  /// A node with I_W⁻¹ at the reference yaw of xref.
  NodeSpec makeNode(const Contacts& contacts, const std::array<Vector3, kFeet>& footholds, const Vector12& xref) const;
  /// Foothold of foot i as the dynamics and constraints see it: r*ᵢ, or the state's (x, y) at foothold height.
  Vector3 foothold(const NodeSpec& node, int foot, const Eigen::Ref<const StateVector>& x) const;
  /// shᵢ = p + Rz(ψ) sᵢ.
  Vector3 shoulder(int foot, const Eigen::Ref<const StateVector>& x) const;

  // ---- dynamics ----
  void dynamics(const NodeSpec& node, const Eigen::Ref<const StateVector>& x, const Eigen::Ref<const ControlVector>& u,
                Eigen::Ref<StateVector> next) const;
  void dynamicsDerivatives(const NodeSpec& node, const Eigen::Ref<const StateVector>& x,
                           const Eigen::Ref<const ControlVector>& u, Eigen::Ref<MatrixXX> Fx,
                           Eigen::Ref<MatrixXU> Fu) const;
  /// Σₘ λₘ ∇²fₘ over the 12 centroidal rows of the next state, ADDED into Hux (nu × nx): f is linear in x
  /// and in u separately; its bilinear lever-arm terms give ∂²/∂fᵢ∂p = −[μ]× (nonlinear, footsteps) and
  /// ∂²/∂fᵢ∂rᵢ = ([μ]×)_{:,xy} (footsteps), μ = Δt² I_W⁻ᵀ λ_θ + Δt I_W⁻ᵀ λ_ω. Independent of x and u.
  void dynamicsHessian(const NodeSpec& node, const Eigen::Ref<const Vector12>& lambda, Eigen::Ref<MatrixUX> Hux) const;
  /// The DDP backward pass's products W = V Fx, FxᵀVFx, FuᵀVFx, FuᵀVFu for the Fx, Fu of
  /// dynamicsDerivatives, using their structure (Fx = I + a few Δt-scaled 3×3 blocks; each foot's Fu
  /// column block = L + U Aⱼ with Aⱼ = I_W⁻¹[rⱼ − c]×): O(n²) instead of O(n³) per product.
  void valueProducts(const MatrixXX& Fx, const MatrixXU& Fu, const MatrixXX& V, MatrixXX& W, MatrixXX& FxVFx,
                     MatrixUX& FuVFx, MatrixUU& FuVFu) const;
  void stepDynamics(const StepSpec& step, const Eigen::Ref<const StateVector>& x,
                    const Eigen::Ref<const ControlVector>& du, Eigen::Ref<StateVector> next) const;
  /// Fx = I, Fu = the selection of the moved foothold coordinates.
  void stepDerivatives(const StepSpec& step, Eigen::Ref<MatrixXX> Fx, Eigen::Ref<MatrixXU> Fu) const;

  // ---- objective terms (both transcriptions). Each returns its value and ADDS its gradient and
  // Hessian into the buffers given (nullptr: not wanted). Hessians are exact. ----

  /// ℓ_x = Σⱼ wⱼ (xⱼ − x*ⱼ)².
  double trackingCost(const NodeSpec& node, const Eigen::Ref<const StateVector>& x, StateVector* gx, MatrixXX* Hxx) const;
  /// ℓ_f = w_f Σᵢ ‖fᵢ − (0, 0, m g / n_c)‖² over the stance feet.
  double forceCost(const NodeSpec& node, const Eigen::Ref<const ControlVector>& u, ControlVector* gu, MatrixUU* Huu) const;
  /// ℓ_r = w_r Σᵢ ‖(shᵢ − rᵢ)_xy‖² over the stance feet (footstep variant; 0 otherwise).
  double footholdCost(const NodeSpec& node, const Eigen::Ref<const StateVector>& x, StateVector* gx, MatrixXX* Hxx) const;

  // ---- constraints ----

  /// The friction pyramid and f_z bounds of one stance foot as C f ≤ b: rows ±f_x − μ f_z ≤ 0,
  /// ±f_y − μ f_z ≤ 0, −f_z ≤ −f_min, f_z ≤ f_max.
  static constexpr int kFrictionRows = 6;
  const Eigen::Matrix<double, kFrictionRows, 3>& frictionMatrix() const { return frictionC_; }
  const Eigen::Matrix<double, kFrictionRows, 1>& frictionBound() const { return frictionB_; }
  /// Kinematic limit of foot i: c = ‖shᵢ − rᵢ‖² − d_lim² ≤ 0, its gradient over x and exact Hessian
  /// (both ADDED, scaled by `scale`, into the buffers given).
  double kinematic(const NodeSpec& node, int foot, const Eigen::Ref<const StateVector>& x, double scale,
                   StateVector* grad, MatrixXX* hess) const;
  /// Height bound of the node: c = z* − height_drop − p_z ≤ 0 (m). Linear: ∇c = −e_z, ∇²c = 0.
  double height(const NodeSpec& node, const Eigen::Ref<const StateVector>& x) const {
    return node.xref[2] - config_.heightDrop - x[2];
  }
  /// Whether the height rows hold (the transcriptions have them, their penalties and terms are nonzero):
  /// height_bound on; or auto and d_lim below standingReach(), where any plan meeting the limit crouches.
  bool heightBounded() const { return heightBounded_; }
  /// The least ‖shᵢ − rᵢ‖ of a stance foot with the CoM at the reference height: its foothold under its
  /// shoulder, the distance straight down (m).
  double standingReach() const;

  // ---- penalty form (the paper's DDP): w Σ (row⁺)², Gauss–Newton Hessians ----

  double frictionPenalty(const NodeSpec& node, const Eigen::Ref<const ControlVector>& u, ControlVector* gu,
                         MatrixUU* Huu) const;
  double kinematicPenalty(const NodeSpec& node, const Eigen::Ref<const StateVector>& x, StateVector* gx,
                          MatrixXX* Hxx) const;
  double heightPenalty(const NodeSpec& node, const Eigen::Ref<const StateVector>& x, StateVector* gx,
                       MatrixXX* Hxx) const;

  // ---- augmented-Lagrangian form (the constrained DDP): rows g ≤ 0 with multipliers λ ≥ 0, penalty
  // ρ and cap λ_max enter as the PHR term ψ = (max(0, λ + ρ g)² − λ²) / (2ρ) while λ + ρ g ≤ λ_max,
  // continued linearly with slope λ_max beyond (an exact ℓ1 penalty of weight λ_max on a row whose
  // multiplier is capped). Its gradient is λ̂ ∇g with λ̂ = min(λ_max, max(0, λ + ρ g)), the first-order
  // multiplier update; its Hessian is exact: ρ ∇g ∇gᵀ (where 0 < λ + ρ g < λ_max) + λ̂ ∇²g. ψ is C¹; its
  // Hessian jumps where λ + ρ g crosses 0 or λ_max. ----

  /// ψ of the friction rows of the stance feet (λ: m.friction).
  double frictionAugmented(const NodeSpec& node, const Eigen::Ref<const ControlVector>& u, const NodeMultipliers& m,
                           double rho, double cap, ControlVector* gu, MatrixUU* Huu) const;
  /// ψ of the kinematic rows of the stance feet (λ: m.kinematic; none when !m.stateRows).
  double kinematicAugmented(const NodeSpec& node, const Eigen::Ref<const StateVector>& x, const NodeMultipliers& m,
                            double rho, double cap, StateVector* gx, MatrixXX* Hxx) const;
  /// ψ of the height row (λ: m.height; none when !m.stateRows).
  double heightAugmented(const NodeSpec& node, const Eigen::Ref<const StateVector>& x, const NodeMultipliers& m,
                         double rho, double cap, StateVector* gx, MatrixXX* Hxx) const;
  /// The rows' values g (by foot; 0 for feet without them), for the multiplier updates and the stopping test.
  void frictionRows(const NodeSpec& node, const Eigen::Ref<const ControlVector>& u,
                    std::array<Eigen::Matrix<double, 6, 1>, kFeet>& g) const;
  void kinematicRows(const NodeSpec& node, const Eigen::Ref<const StateVector>& x, Eigen::Vector4d& g) const;

 private:
  // Lever arm of foot i: rᵢ − c.
  Vector3 leverArm(const NodeSpec& node, int foot, const Eigen::Ref<const StateVector>& x) const;

  OcpConfig config_;
  RobotConstants robot_;
  Variant variant_;
  Matrix3 inertiaInverseBody_;
  bool heightBounded_ = false;
  Eigen::Matrix<double, kFrictionRows, 3> frictionC_;
  Eigen::Matrix<double, kFrictionRows, 1> frictionB_;
};

}  // namespace ocp
