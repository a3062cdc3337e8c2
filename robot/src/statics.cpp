#include "robot/statics.hpp"

#include <Eigen/QR>
#include <stdexcept>

namespace robot {

StaticEquilibrium staticEquilibrium(const Model& model, Data& data, const Eigen::Ref<const ConfigVector>& q,
                                    const std::vector<int>& contactFrames) {
  const int nc = static_cast<int>(contactFrames.size());
  if (nc == 0) throw std::invalid_argument("staticEquilibrium: no contact to stand on");
  const Eigen::VectorXd g = gravityTerm(model, data, q);
  forwardKinematics(model, data, q);
  Eigen::MatrixXd Jc(3 * nc, model.nv);
  Matrix6X J(6, model.nv);
  for (int c = 0; c < nc; ++c) {
    frameJacobian(model, data, contactFrames[c], ReferenceFrame::LOCAL_WORLD_ALIGNED, J);
    Jc.middleRows<3>(3 * c) = J.topRows<3>();
  }
  StaticEquilibrium out;
  // base rows: J_c,uᵀ f = g_u (6 equations, 3 nc unknowns): least-norm f.
  const Eigen::MatrixXd A = Jc.leftCols<6>().transpose();
  out.forces = A.completeOrthogonalDecomposition().solve(g.head<6>());
  if ((A * out.forces - g.head<6>()).norm() > 1e-9 * (1.0 + g.head<6>().norm())) {
    throw std::invalid_argument("staticEquilibrium: the contacts cannot carry the base wrench");
  }
  out.tau = g.tail(model.njoints()) - Jc.rightCols(model.njoints()).transpose() * out.forces;
  return out;
}

}  // namespace robot
