#include "ocp/formulation.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "robot/algorithms.hpp"
#include "robot/solo12.hpp"

namespace ocp {

using robot::skew;

// (the names are the config's: robot::config::EnumNames in ocp/config.hpp)
Variant parseVariant(const std::string& name) {
  if (const auto v = robot::config::findName<Variant>(name)) return *v;
  throw std::invalid_argument("unknown MPC variant '" + name + "' (known: " + robot::config::names<Variant>() + ")");
}

SolveClock parseSolveClock(const std::string& name) {
  if (const auto c = robot::config::findName<SolveClock>(name)) return *c;
  throw std::invalid_argument("unknown solve clock '" + name + "' (known: " + robot::config::names<SolveClock>() + ")");
}

std::string variantName(Variant v) { return robot::config::name(v); }

RobotConstants RobotConstants::fromModel(const robot::Model& model, const Eigen::VectorXd& qj) {
  robot::Data data(model);
  const robot::ConfigVector q = robot::configuration(model, Vector3::Zero(), Matrix3::Identity(), qj);
  RobotConstants out;
  out.inertia = robot::centroidalCompositeInertia(model, data, q);  // base at the identity: base frame
  out.mass = data.mass;
  out.comInBase = data.com;
  out.comHeight = robot::solo12::standingConfiguration(model, qj)[2] + out.comInBase.z();
  out.gravity = -model.gravity.z();
  // The "shoulder" of the heuristic and of the kinematic limit is the point above where the foot stands
  // with the leg vertical (q = 0: the foot's x, y, at the HAA joint's height), not the HAA joint itself,
  // which the leg's lateral offsets put 6 cm further in.
  robot::forwardKinematics(model, data, robot::configuration(model, Vector3::Zero(), Matrix3::Identity(),
                                                             Eigen::VectorXd::Zero(model.njoints())));
  const auto feet = robot::solo12::footFrameIds(model);
  const auto shoulders = robot::solo12::shoulderFrameIds(model);
  for (int i = 0; i < kFeet; ++i) {
    const Vector3 p(data.oMf[feet[i]].p.x(), data.oMf[feet[i]].p.y(), data.oMf[shoulders[i]].p.z());
    out.shoulders[i] = p - out.comInBase;
  }
  return out;
}

CentroidalFormulation::CentroidalFormulation(const OcpConfig& config, const RobotConstants& robot, Variant variant)
    : config_(config), robot_(robot), variant_(variant), inertiaInverseBody_(robot.inertia.inverse()) {
  config_.validate();
  const double mu = config_.mu;
  frictionC_ << 1, 0, -mu, -1, 0, -mu, 0, 1, -mu, 0, -1, -mu, 0, 0, -1, 0, 0, 1;
  frictionB_ << 0, 0, 0, 0, -config_.fzMin, config_.fzMax;
  heightBounded_ = config_.heightBound == HeightBound::On ||
                   (config_.heightBound == HeightBound::Auto && config_.kinematicLimit < standingReach());
}

double CentroidalFormulation::standingReach() const {
  double reach = std::numeric_limits<double>::infinity();
  for (const Vector3& sh : robot_.shoulders) reach = std::min(reach, robot_.comHeight + sh.z() - config_.footholdHeight);
  return reach;
}

NodeSpec CentroidalFormulation::makeNode(const Contacts& contacts, const std::array<Vector3, kFeet>& footholds,
                                         const Vector12& xref) const {
  NodeSpec n;
  n.contacts = contacts;
  n.footholds = footholds;
  n.xref = xref;
  const Matrix3 Rz = Eigen::AngleAxisd(xref[5], Vector3::UnitZ()).toRotationMatrix();
  n.inertiaInverse = Rz * inertiaInverseBody_ * Rz.transpose();
  return n;
}

Vector3 CentroidalFormulation::foothold(const NodeSpec& node, int foot, const Eigen::Ref<const StateVector>& x) const {
  if (variant_ == Variant::Footsteps) return {x[12 + 2 * foot], x[13 + 2 * foot], config_.footholdHeight};
  return node.footholds[foot];
}

Vector3 CentroidalFormulation::shoulder(int foot, const Eigen::Ref<const StateVector>& x) const {
  const double c = std::cos(x[5]), s = std::sin(x[5]);
  const Vector3& sh = robot_.shoulders[foot];
  return {x[0] + c * sh.x() - s * sh.y(), x[1] + s * sh.x() + c * sh.y(), x[2] + sh.z()};
}

Vector3 CentroidalFormulation::leverArm(const NodeSpec& node, int foot, const Eigen::Ref<const StateVector>& x) const {
  const Vector3 centre = variant_ == Variant::Linear ? Vector3(node.xref.head<3>()) : Vector3(x.head<3>());
  return foothold(node, foot, x) - centre;
}

// ---------------------------------------------------------------- dynamics

void CentroidalFormulation::dynamics(const NodeSpec& node, const Eigen::Ref<const StateVector>& x,
                                     const Eigen::Ref<const ControlVector>& u, Eigen::Ref<StateVector> next) const {
  const double dt = config_.dt;
  Vector3 force = Vector3::Zero(), torque = Vector3::Zero();
  for (int i = 0, j = 0; i < kFeet; ++i) {
    if (!node.contacts[i]) continue;
    const Vector3 f = u.segment<3>(3 * j++);
    force += f;
    torque += leverArm(node, i, x).cross(f);
  }
  next = x;
  next.segment<3>(6) += dt * (force / robot_.mass + Vector3(0.0, 0.0, -robot_.gravity));
  next.segment<3>(9) += dt * (node.inertiaInverse * torque);
  next.head<3>() += dt * next.segment<3>(6);
  next.segment<3>(3) += dt * next.segment<3>(9);
}

void CentroidalFormulation::dynamicsDerivatives(const NodeSpec& node, const Eigen::Ref<const StateVector>& x,
                                                const Eigen::Ref<const ControlVector>& u, Eigen::Ref<MatrixXX> Fx,
                                                Eigen::Ref<MatrixXU> Fu) const {
  const double dt = config_.dt, dt2 = dt * dt;
  Fx.setIdentity();
  Fx.block<3, 3>(0, 6).diagonal().setConstant(dt);
  Fx.block<3, 3>(3, 9).diagonal().setConstant(dt);
  Fu.setZero();
  const Matrix3& Iinv = node.inertiaInverse;
  Matrix3 dTorqueDp = Matrix3::Zero();  // ∂/∂p Σ (rᵢ − p) × fᵢ = Σ [fᵢ]×
  for (int i = 0, j = 0; i < kFeet; ++i) {
    if (!node.contacts[i]) continue;
    const Vector3 f = u.segment<3>(3 * j);
    const Matrix3 A = Iinv * skew(leverArm(node, i, x));  // ∂ω⁺/∂f = Δt I⁻¹ [r − c]×
    Fu.block<3, 3>(0, 3 * j).diagonal().setConstant(dt2 / robot_.mass);
    Fu.block<3, 3>(3, 3 * j) = dt2 * A;
    Fu.block<3, 3>(6, 3 * j).diagonal().setConstant(dt / robot_.mass);
    Fu.block<3, 3>(9, 3 * j) = dt * A;
    if (variant_ != Variant::Linear) dTorqueDp += skew(f);
    if (variant_ == Variant::Footsteps) {
      // ∂/∂rᵢ (rᵢ − p) × fᵢ = −[fᵢ]×, over (x, y)
      const Eigen::Matrix<double, 3, 2> dr = -(Iinv * skew(f)).leftCols<2>();
      Fx.block<3, 2>(3, 12 + 2 * i) = dt2 * dr;
      Fx.block<3, 2>(9, 12 + 2 * i) = dt * dr;
    }
    ++j;
  }
  if (variant_ != Variant::Linear) {
    Fx.block<3, 3>(3, 0) += dt2 * Iinv * dTorqueDp;
    Fx.block<3, 3>(9, 0) += dt * Iinv * dTorqueDp;
  }
}

void CentroidalFormulation::dynamicsHessian(const NodeSpec& node, const Eigen::Ref<const Vector12>& lambda,
                                            Eigen::Ref<MatrixUX> Hux) const {
  if (variant_ == Variant::Linear) return;
  const double dt = config_.dt;
  const Vector3 mu = node.inertiaInverse.transpose() * (dt * dt * lambda.segment<3>(3) + dt * lambda.segment<3>(9));
  const Matrix3 M = skew(mu);
  for (int i = 0, j = 0; i < kFeet; ++i) {
    if (!node.contacts[i]) continue;
    Hux.block<3, 3>(3 * j, 0) -= M;
    if (variant_ == Variant::Footsteps) Hux.block<3, 2>(3 * j, 12 + 2 * i) += M.leftCols<2>();
    ++j;
  }
}

void CentroidalFormulation::valueProducts(const MatrixXX& Fx, const MatrixXU& Fu, const MatrixXX& V, MatrixXX& W,
                                          MatrixXX& FxVFx, MatrixUX& FuVFx, MatrixUU& FuVFu) const {
  // Blocks: P = p (0:3), T = θ (3:6), B = v (6:9), O = ω (9:12), R = footholds (12:20).
  // Fx = I + E with E[P,B] = Δt I, E[T,O] = Δt I, and for X ∈ {P, R}: E[T,X] = Δt² G_X, E[O,X] = Δt G_X
  // (G_P = I_W⁻¹ Σ[fᵢ]×, G_Rᵢ = −(I_W⁻¹[fᵢ]×)_xy). Fu_j = L + U A_j, L = [αI; 0; γI; 0], U = [0; Δt²I; 0; ΔtI].
  const double dt = config_.dt, dt2 = dt * dt, alpha = dt2 / robot_.mass, gamma = dt / robot_.mass;
  const int nu = static_cast<int>(Fu.cols());
  const bool coupled = variant_ != Variant::Linear, footsteps = variant_ == Variant::Footsteps;
  using Cols3 = Eigen::Matrix<double, Eigen::Dynamic, 3, 0, kMaxState, 3>;
  using Rows3 = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxState>;
  const Matrix3 GP = Fx.block<3, 3>(9, 0) / dt;                             // I_W⁻¹ Σ[fᵢ]×
  const Eigen::Matrix<double, 3, 8> GR = footsteps ? Eigen::Matrix<double, 3, 8>(Fx.block<3, 8>(9, 12) / dt)
                                                   : Eigen::Matrix<double, 3, 8>::Zero();
  // W = V Fx = V + V E (all inner dimensions are 3: coefficient-based products)
  const Cols3 Z = dt2 * V.middleCols<3>(3) + dt * V.middleCols<3>(9);
  W = V;
  W.middleCols<3>(6) += dt * V.middleCols<3>(0);
  W.middleCols<3>(9) += dt * V.middleCols<3>(3);
  if (coupled) W.leftCols<3>() += Z.lazyProduct(GP);
  if (footsteps) W.middleCols<8>(12) += Z.lazyProduct(GR);
  // FxᵀVFx = W + Eᵀ W
  const Rows3 Zr = dt2 * W.middleRows<3>(3) + dt * W.middleRows<3>(9);
  FxVFx = W;
  FxVFx.middleRows<3>(6) += dt * W.middleRows<3>(0);
  FxVFx.middleRows<3>(9) += dt * W.middleRows<3>(3);
  if (coupled) FxVFx.topRows<3>() += GP.transpose().lazyProduct(Zr);
  if (footsteps) FxVFx.middleRows<8>(12) += GR.transpose().lazyProduct(Zr);
  // Fuᵀ V Fx and Fuᵀ V Fu, foot by foot
  const Rows3 Lw = alpha * W.middleRows<3>(0) + gamma * W.middleRows<3>(6);
  const Cols3 VL = alpha * V.middleCols<3>(0) + gamma * V.middleCols<3>(6);
  const int nc = nu / 3;
  std::array<Matrix3, kFeet> A, a, b;
  for (int j = 0; j < nc; ++j) {
    A[j] = Fu.block<3, 3>(9, 3 * j) / dt;
    FuVFx.middleRows<3>(3 * j) = Lw + A[j].transpose().lazyProduct(Zr);
    const Cols3 Y = VL + Z.lazyProduct(A[j]);
    a[j] = alpha * Y.middleRows<3>(0) + gamma * Y.middleRows<3>(6);
    b[j] = dt2 * Y.middleRows<3>(3) + dt * Y.middleRows<3>(9);
  }
  for (int k = 0; k < nc; ++k) {
    for (int j = 0; j < nc; ++j) FuVFu.block<3, 3>(3 * k, 3 * j) = a[j] + A[k].transpose() * b[j];
  }
}

void CentroidalFormulation::stepDynamics(const StepSpec& step, const Eigen::Ref<const StateVector>& x,
                                         const Eigen::Ref<const ControlVector>& du, Eigen::Ref<StateVector> next) const {
  next = x;
  for (int i = 0, j = 0; i < kFeet; ++i) {
    if (step.touchdown[i]) next.segment<2>(12 + 2 * i) += du.segment<2>(2 * j++);
  }
}

void CentroidalFormulation::stepDerivatives(const StepSpec& step, Eigen::Ref<MatrixXX> Fx, Eigen::Ref<MatrixXU> Fu) const {
  Fx.setIdentity();
  Fu.setZero();
  for (int i = 0, j = 0; i < kFeet; ++i) {
    if (!step.touchdown[i]) continue;
    Fu(12 + 2 * i, 2 * j) = 1.0;
    Fu(13 + 2 * i, 2 * j + 1) = 1.0;
    ++j;
  }
}

// ---------------------------------------------------------------- objective terms

double CentroidalFormulation::trackingCost(const NodeSpec& node, const Eigen::Ref<const StateVector>& x,
                                           StateVector* gx, MatrixXX* Hxx) const {
  const Vector12 e = x.head<12>() - node.xref;
  const Vector12& w = config_.stateWeights;
  if (gx) gx->head<12>() += 2.0 * w.cwiseProduct(e);
  if (Hxx) Hxx->topLeftCorner<12, 12>().diagonal() += 2.0 * w;
  return e.dot(w.cwiseProduct(e));
}

double CentroidalFormulation::forceCost(const NodeSpec& node, const Eigen::Ref<const ControlVector>& u,
                                        ControlVector* gu, MatrixUU* Huu) const {
  const int nc = stanceCount(node.contacts);
  if (nc == 0) return 0.0;
  const double w = config_.forceWeight, fz = robot_.mass * robot_.gravity / nc;
  double cost = 0.0;
  for (int j = 0; j < nc; ++j) {
    const Vector3 e = u.segment<3>(3 * j) - Vector3(0.0, 0.0, fz);
    cost += w * e.squaredNorm();
    if (gu) gu->segment<3>(3 * j) += 2.0 * w * e;
  }
  if (Huu) Huu->diagonal().head(3 * nc).array() += 2.0 * w;
  return cost;
}

double CentroidalFormulation::footholdCost(const NodeSpec& node, const Eigen::Ref<const StateVector>& x,
                                           StateVector* gx, MatrixXX* Hxx) const {
  if (variant_ != Variant::Footsteps) return 0.0;
  const double w = config_.footholdWeight;
  const double c = std::cos(x[5]), s = std::sin(x[5]);
  double cost = 0.0;
  for (int i = 0; i < kFeet; ++i) {
    if (!node.contacts[i]) continue;
    const Vector3& sh = robot_.shoulders[i];
    const Eigen::Vector2d rs(c * sh.x() - s * sh.y(), s * sh.x() + c * sh.y());  // (Rz s)_xy
    const Eigen::Vector2d drs(-rs.y(), rs.x());                                  // ∂/∂ψ (Rz s)_xy
    const Eigen::Vector2d e = x.head<2>() + rs - x.segment<2>(12 + 2 * i);       // (sh − r)_xy
    cost += w * e.squaredNorm();
    const int r = 12 + 2 * i;
    if (gx) {
      gx->head<2>() += 2.0 * w * e;
      (*gx)[5] += 2.0 * w * e.dot(drs);
      gx->segment<2>(r) -= 2.0 * w * e;
    }
    if (Hxx) {
      MatrixXX& H = *Hxx;
      H.block<2, 2>(0, 0).diagonal().array() += 2.0 * w;
      H.block<2, 2>(r, r).diagonal().array() += 2.0 * w;
      H.block<2, 2>(0, r).diagonal().array() -= 2.0 * w;
      H.block<2, 2>(r, 0).diagonal().array() -= 2.0 * w;
      H.block<2, 1>(0, 5) += 2.0 * w * drs;
      H.block<1, 2>(5, 0) += 2.0 * w * drs.transpose();
      H.block<2, 1>(r, 5) -= 2.0 * w * drs;
      H.block<1, 2>(5, r) -= 2.0 * w * drs.transpose();
      H(5, 5) += 2.0 * w * (drs.squaredNorm() - e.dot(rs));  // ∂²(Rz s)/∂ψ² = −Rz s
    }
  }
  return cost;
}

// ---------------------------------------------------------------- constraints

double CentroidalFormulation::kinematic(const NodeSpec& node, int foot, const Eigen::Ref<const StateVector>& x,
                                        double scale, StateVector* grad, MatrixXX* hess) const {
  const double c = std::cos(x[5]), s = std::sin(x[5]);
  const Vector3& sh = robot_.shoulders[foot];
  const Vector3 rs(c * sh.x() - s * sh.y(), s * sh.x() + c * sh.y(), sh.z());  // Rz s
  const Vector3 drs(-rs.y(), rs.x(), 0.0);                                      // ∂/∂ψ Rz s
  const Vector3 d = x.head<3>() + rs - foothold(node, foot, x);
  const double value = d.squaredNorm() - config_.kinematicLimit * config_.kinematicLimit;
  const bool free = variant_ == Variant::Footsteps;
  const int r = 12 + 2 * foot;
  if (grad) {
    grad->head<3>() += scale * 2.0 * d;
    (*grad)[5] += scale * 2.0 * d.dot(drs);
    if (free) grad->segment<2>(r) -= scale * 2.0 * d.head<2>();
  }
  if (hess) {
    MatrixXX& H = *hess;
    const double k = 2.0 * scale;
    H.block<3, 3>(0, 0).diagonal().array() += k;
    H.block<3, 1>(0, 5) += k * drs;
    H.block<1, 3>(5, 0) += k * drs.transpose();
    H(5, 5) += k * (drs.squaredNorm() - d.head<2>().dot(rs.head<2>()));
    if (free) {
      H.block<2, 2>(r, r).diagonal().array() += k;
      H.block<2, 2>(0, r).diagonal().array() -= k;
      H.block<2, 2>(r, 0).diagonal().array() -= k;
      H.block<2, 1>(r, 5) -= k * drs.head<2>();
      H.block<1, 2>(5, r) -= k * drs.head<2>().transpose();
    }
  }
  return value;
}

double CentroidalFormulation::frictionPenalty(const NodeSpec& node, const Eigen::Ref<const ControlVector>& u,
                                              ControlVector* gu, MatrixUU* Huu) const {
  const double w = config_.frictionWeight;
  double cost = 0.0;
  for (int j = 0; j < stanceCount(node.contacts); ++j) {
    const Eigen::Matrix<double, kFrictionRows, 1> g = frictionC_ * u.segment<3>(3 * j) - frictionB_;
    for (int row = 0; row < kFrictionRows; ++row) {
      if (g[row] <= 0.0) continue;
      const Eigen::Matrix<double, 1, 3> a = frictionC_.row(row);
      cost += w * g[row] * g[row];
      if (gu) gu->segment<3>(3 * j) += 2.0 * w * g[row] * a.transpose();
      if (Huu) Huu->block<3, 3>(3 * j, 3 * j) += 2.0 * w * a.transpose() * a;
    }
  }
  return cost;
}

double CentroidalFormulation::kinematicPenalty(const NodeSpec& node, const Eigen::Ref<const StateVector>& x,
                                               StateVector* gx, MatrixXX* Hxx) const {
  const double w = config_.kinematicWeight;
  if (w == 0.0) return 0.0;
  double cost = 0.0;
  StateVector grad(nx());
  for (int i = 0; i < kFeet; ++i) {
    if (!node.contacts[i]) continue;
    grad.setZero();
    const double c = kinematic(node, i, x, 1.0, &grad, nullptr);
    if (c <= 0.0) continue;
    cost += w * c * c;
    if (gx) *gx += 2.0 * w * c * grad;
    if (Hxx) *Hxx += 2.0 * w * grad * grad.transpose();  // Gauss–Newton
  }
  return cost;
}

double CentroidalFormulation::heightPenalty(const NodeSpec& node, const Eigen::Ref<const StateVector>& x,
                                            StateVector* gx, MatrixXX* Hxx) const {
  const double w = config_.heightWeight, c = height(node, x);
  if (!heightBounded_ || w == 0.0 || c <= 0.0) return 0.0;
  if (gx) (*gx)[2] -= 2.0 * w * c;
  if (Hxx) (*Hxx)(2, 2) += 2.0 * w;
  return w * c * c;
}

// ---------------------------------------------------------------- augmented-Lagrangian form

void CentroidalFormulation::frictionRows(const NodeSpec& node, const Eigen::Ref<const ControlVector>& u,
                                         std::array<Eigen::Matrix<double, 6, 1>, kFeet>& g) const {
  for (int i = 0, j = 0; i < kFeet; ++i) {
    g[i].setZero();
    if (node.contacts[i]) g[i] = frictionC_ * u.segment<3>(3 * j++) - frictionB_;
  }
}

void CentroidalFormulation::kinematicRows(const NodeSpec& node, const Eigen::Ref<const StateVector>& x,
                                          Eigen::Vector4d& g) const {
  for (int i = 0; i < kFeet; ++i) g[i] = node.contacts[i] ? kinematic(node, i, x, 1.0, nullptr, nullptr) : 0.0;
}

namespace {

// ψ of one row with its multiplier λ, penalty ρ and cap λ_max, and the multiplier of its gradient
// (ψ' = min(λ_max, max(0, λ + ρ g)), the curvature along ∇g (ρ while 0 < λ + ρ g < λ_max, else 0).
struct RowTerm {
  double value, slope, curvature;
};
RowTerm rowTerm(double g, double lambda, double rho, double cap) {
  const double shifted = lambda + rho * g, base = -lambda * lambda / (2.0 * rho);
  if (shifted <= 0.0) return {base, 0.0, 0.0};
  if (shifted <= cap) return {base + shifted * shifted / (2.0 * rho), shifted, rho};
  const double atCap = (cap - lambda) / rho;  // g where λ + ρ g reaches the cap: ψ continues linearly
  return {base + cap * cap / (2.0 * rho) + cap * (g - atCap), cap, 0.0};
}

}  // namespace

double CentroidalFormulation::frictionAugmented(const NodeSpec& node, const Eigen::Ref<const ControlVector>& u,
                                                const NodeMultipliers& m, double rho, double cap, ControlVector* gu,
                                                MatrixUU* Huu) const {
  double value = 0.0;
  for (int i = 0, j = 0; i < kFeet; ++i) {
    if (!node.contacts[i]) continue;
    const Eigen::Matrix<double, kFrictionRows, 1> g = frictionC_ * u.segment<3>(3 * j) - frictionB_;
    for (int row = 0; row < kFrictionRows; ++row) {
      const RowTerm t = rowTerm(g[row], m.friction[i][row], rho, cap);
      value += t.value;
      const Eigen::Matrix<double, 1, 3> a = frictionC_.row(row);
      if (gu && t.slope > 0.0) gu->segment<3>(3 * j) += t.slope * a.transpose();
      if (Huu && t.curvature > 0.0) Huu->block<3, 3>(3 * j, 3 * j) += t.curvature * a.transpose() * a;
    }
    ++j;
  }
  return value;
}

double CentroidalFormulation::kinematicAugmented(const NodeSpec& node, const Eigen::Ref<const StateVector>& x,
                                                 const NodeMultipliers& m, double rho, double cap, StateVector* gx,
                                                 MatrixXX* Hxx) const {
  if (!m.stateRows) return 0.0;
  double value = 0.0;
  const bool derivatives = gx || Hxx;
  StateVector grad(nx());
  for (int i = 0; i < kFeet; ++i) {
    if (!node.contacts[i]) continue;
    if (derivatives) grad.setZero();
    const double g = kinematic(node, i, x, 1.0, derivatives ? &grad : nullptr, nullptr);  // g, ∇g
    const RowTerm t = rowTerm(g, m.kinematic[i], rho, cap);
    value += t.value;
    if (!derivatives || t.slope <= 0.0) continue;
    if (gx) *gx += t.slope * grad;
    if (Hxx) {
      kinematic(node, i, x, t.slope, nullptr, Hxx);  // ψ' ∇²g
      if (t.curvature > 0.0) *Hxx += t.curvature * grad * grad.transpose();
    }
  }
  return value;
}

double CentroidalFormulation::heightAugmented(const NodeSpec& node, const Eigen::Ref<const StateVector>& x,
                                              const NodeMultipliers& m, double rho, double cap, StateVector* gx,
                                              MatrixXX* Hxx) const {
  if (!m.stateRows || !heightBounded_) return 0.0;
  const RowTerm t = rowTerm(height(node, x), m.height, rho, cap);
  if (gx) (*gx)[2] -= t.slope;
  if (Hxx) (*Hxx)(2, 2) += t.curvature;
  return t.value;
}

}  // namespace ocp
