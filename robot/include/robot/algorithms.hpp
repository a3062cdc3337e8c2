#pragma once
// Rigid-body algorithms as free functions on (const Model&, Data&): kinematics, frame Jacobians,
// RNEA, CRBA, centre of mass and the centroidal composite inertia, configuration-space operations.
// None allocates after Data is constructed. q, v, a are nq, nv, nv vectors (see Model).
#include "robot/data.hpp"

namespace robot {

using ConfigVector = Eigen::VectorXd;
using TangentVector = Eigen::VectorXd;
using Matrix6X = Eigen::Matrix<double, 6, Eigen::Dynamic>;
using Matrix3X = Eigen::Matrix<double, 3, Eigen::Dynamic>;

/// How a frame quantity is expressed.
/// LOCAL: in the frame itself. WORLD: spatial quantity at the world origin, world axes.
/// LOCAL_WORLD_ALIGNED: at the frame's origin, world axes (linear part = velocity of the point).
enum class ReferenceFrame { LOCAL, WORLD, LOCAL_WORLD_ALIGNED };

// ---- kinematics (kinematics.cpp) ----

/// Placements liMi, oMi of every body and oMf of every frame (level 0).
void forwardKinematics(const Model& model, Data& data, const Eigen::Ref<const ConfigVector>& q);
/// + body twists data.v (level 1).
void forwardKinematics(const Model& model, Data& data, const Eigen::Ref<const ConfigVector>& q,
                       const Eigen::Ref<const TangentVector>& v);
/// + body spatial accelerations data.a (level 2). With a = 0 the frame accelerations below are the drift J̇·v.
void forwardKinematics(const Model& model, Data& data, const Eigen::Ref<const ConfigVector>& q,
                       const Eigen::Ref<const TangentVector>& v, const Eigen::Ref<const TangentVector>& a);

/// Twist of a frame (needs level 1).
Motion frameVelocity(const Model& model, const Data& data, int frameId, ReferenceFrame rf);
/// Classical acceleration of a frame: linear part = second derivative of the frame origin's position,
/// angular part = angular acceleration (needs level 2). In LOCAL_WORLD_ALIGNED, equals J q̈ + J̇ v.
Motion frameClassicalAcceleration(const Model& model, const Data& data, int frameId, ReferenceFrame rf);
/// The 6 × nv frame Jacobian (needs level 0): frameVelocity(rf) = J v. Columns outside the frame's
/// support are zero.
void frameJacobian(const Model& model, const Data& data, int frameId, ReferenceFrame rf, Eigen::Ref<Matrix6X> J);

// ---- dynamics (dynamics.cpp) ----

/// Recursive Newton–Euler: τ = M(q) a + b(q, v) (data.tau; also fills the kinematics at level 2).
const Eigen::VectorXd& rnea(const Model& model, Data& data, const Eigen::Ref<const ConfigVector>& q,
                            const Eigen::Ref<const TangentVector>& v, const Eigen::Ref<const TangentVector>& a);
/// b(q, v) = C(q, v) v + g(q) (data.nle).
const Eigen::VectorXd& nonLinearEffects(const Model& model, Data& data, const Eigen::Ref<const ConfigVector>& q,
                                        const Eigen::Ref<const TangentVector>& v);
/// g(q) (data.g).
const Eigen::VectorXd& gravityTerm(const Model& model, Data& data, const Eigen::Ref<const ConfigVector>& q);
/// Composite rigid-body algorithm: M(q) (data.M, symmetric, both triangles).
const Eigen::MatrixXd& crba(const Model& model, Data& data, const Eigen::Ref<const ConfigVector>& q);
/// Forward dynamics of the free-floating robot: q̈ = M⁻¹(τ − b(q, v)) (data.ddq), through CRBA, RNEA and
/// a Cholesky factorisation (data.llt). τ has nv entries (base wrench, usually 0, then joint torques).
const Eigen::VectorXd& forwardDynamics(const Model& model, Data& data, const Eigen::Ref<const ConfigVector>& q,
                                       const Eigen::Ref<const TangentVector>& v,
                                       const Eigen::Ref<const TangentVector>& tau);

// ---- centre of mass (centroidal.cpp) ----

/// Centre of mass in the world (data.com, data.mass).
const Vector3& centerOfMass(const Model& model, Data& data, const Eigen::Ref<const ConfigVector>& q);
/// CoM Jacobian d com/dt = Jcom v (data.Jcom, 3 × nv); also fills data.com.
const Matrix3X& jacobianCenterOfMass(const Model& model, Data& data, const Eigen::Ref<const ConfigVector>& q);
/// Composite rigid-body inertia of the whole robot about its CoM, world axes (data.Icom): the
/// centroidal model's I in m p̈ = Σ f + m g, I ω̇ = Σ (r − p) × f. Also fills data.com.
const Matrix3& centroidalCompositeInertia(const Model& model, Data& data, const Eigen::Ref<const ConfigVector>& q);

// ---- configuration space (configuration.cpp) ----

/// q ⊕ v: the base moves by exp6 of its twist (local frame, unit time), joints add.
ConfigVector integrate(const Model& model, const Eigen::Ref<const ConfigVector>& q, const Eigen::Ref<const TangentVector>& v);
/// q1 ⊖ q0: the v with integrate(q0, v) = q1.
TangentVector difference(const Model& model, const Eigen::Ref<const ConfigVector>& q0,
                         const Eigen::Ref<const ConfigVector>& q1);
enum class Argument { First, Second };
/// d integrate(q, v) / dq (First) or / dv (Second), nv × nv, in the local tangent spaces.
Eigen::MatrixXd dIntegrate(const Model& model, const Eigen::Ref<const ConfigVector>& q,
                           const Eigen::Ref<const TangentVector>& v, Argument arg);
/// d difference(q0, q1) / dq0 (First) or / dq1 (Second), nv × nv.
Eigen::MatrixXd dDifference(const Model& model, const Eigen::Ref<const ConfigVector>& q0,
                            const Eigen::Ref<const ConfigVector>& q1, Argument arg);
/// Throws std::invalid_argument naming the problem for a wrong size, a NaN or infinite entry or a
/// quaternion whose norm is not 1 (within 1e-6).
void checkConfiguration(const Model& model, const Eigen::Ref<const ConfigVector>& q);
/// Throws std::invalid_argument naming the problem for a wrong size or a non-finite entry.
void checkTangent(const Model& model, const Eigen::Ref<const TangentVector>& v, const char* what);
/// A random valid configuration (joints uniform within their limits, a random base pose).
ConfigVector randomConfiguration(const Model& model, unsigned seed);
/// q at the base pose (p, R) and joint angles qj.
ConfigVector configuration(const Model& model, const Vector3& p, const Matrix3& R, const Eigen::Ref<const Eigen::VectorXd>& qj);
/// The base placement world_M_base encoded in q.
SE3 basePlacement(const Eigen::Ref<const ConfigVector>& q);

}  // namespace robot
