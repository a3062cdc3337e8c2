#pragma once
#include <vector>

#include <Eigen/Cholesky>

#include "robot/model.hpp"

namespace robot {

/// Every buffer and result of the algorithms for one Model, allocated once at construction.
/// Per body i (body frame B_i): liMi = parentMi, oMi = worldMi, v/a = twist and spatial acceleration
/// of B_i in B_i (a = 0 base acceleration; `a_gf` adds the fictitious gravity acceleration used by
/// RNEA), f = net wrench on the subtree rooted at i in B_i (after RNEA), Ycrb = composite inertia of the
/// subtree in B_i (after CRBA or the centroidal pass). One Data per thread; the algorithms never allocate.
struct Data {
  explicit Data(const Model& model);

  std::vector<SE3> liMi, oMi, oMf;
  std::vector<Motion> v, a, a_gf;
  std::vector<Force> f;
  std::vector<Inertia> Ycrb;
  std::vector<double> subtreeMass;
  std::vector<Vector3> subtreeCom;  ///< world frame

  Eigen::VectorXd tau;  ///< RNEA output (nv): base wrench in the base frame, then joint torques
  Eigen::VectorXd nle;  ///< nonlinear effects b(q, v) = C(q, v) v + g(q)
  Eigen::VectorXd g;    ///< generalised gravity g(q)
  Eigen::MatrixXd M;    ///< joint-space mass matrix (nv × nv, both triangles filled)
  Eigen::VectorXd ddq;  ///< forwardDynamics output
  Eigen::LLT<Eigen::MatrixXd> llt;  ///< Cholesky factor of M (after forwardDynamics)

  double mass = 0.0;
  Vector3 com = Vector3::Zero();                  ///< centre of mass in the world (m)
  Eigen::Matrix<double, 3, Eigen::Dynamic> Jcom;  ///< d com / d v (3 × nv)
  Matrix3 Icom = Matrix3::Zero();  ///< composite rotational inertia about the CoM, world axes (kg·m²)

  /// What forwardKinematics last computed: -1 nothing, 0 placements, 1 + velocities, 2 + accelerations.
  int kinematicsLevel = -1;
};

}  // namespace robot
