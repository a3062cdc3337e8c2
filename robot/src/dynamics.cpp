// Inverse dynamics (recursive Newton–Euler) and the joint-space mass matrix (composite rigid body),
// after Featherstone, "Rigid Body Dynamics Algorithms", §5.3 and §6.2, for a floating base.
#include "internal.hpp"

namespace robot {
namespace {

// RNEA with gravity entered as a fictitious upward acceleration of the base. Without HasV (HasA) the
// velocity (acceleration) is zero and `v` (`a`) is not read. Writes the generalised forces into `out`.
template <bool HasV, bool HasA>
void rneaPass(const Model& model, Data& data, const Eigen::Ref<const ConfigVector>& q,
              const Eigen::Ref<const TangentVector>& v, const Eigen::Ref<const TangentVector>& a,
              Eigen::VectorXd& out) {
  detail::placements(model, data, q);
  data.kinematicsLevel = -1;  // oMf is not updated here: frame queries need forwardKinematics again
  data.v[0] = HasV ? Motion(v.head<6>()) : Motion::Zero();
  data.a_gf[0] = HasA ? Motion(a.head<6>()) : Motion::Zero();
  data.a_gf[0].v -= data.oMi[0].R.transpose() * model.gravity;
  const Inertia& I0 = model.bodies[0].inertia;
  data.f[0] = I0 * data.a_gf[0];
  if (HasV) data.f[0] += data.v[0].crossDual(I0 * data.v[0]);

  for (int i = 1; i < model.nbodies(); ++i) {
    const Body& b = model.bodies[i];
    const SE3& X = data.liMi[i];
    const Inertia& I = b.inertia;
    data.a_gf[i] = X.actInv(data.a_gf[b.parent]);
    if (HasA) data.a_gf[i].w += b.axis * a[b.idxV];
    if (HasV) {
      // v_i = X v_parent + S q̇;  a_i = X a_parent + S q̈ + v_i × S q̇, with v × (0, s) = (v × s, w × s)
      const Vector3 sqd = b.axis * v[b.idxV];
      data.v[i] = X.actInv(data.v[b.parent]);
      data.a_gf[i].v += data.v[i].v.cross(sqd);
      data.a_gf[i].w += data.v[i].w.cross(sqd);
      data.v[i].w += sqd;
      data.f[i] = I * data.a_gf[i] + data.v[i].crossDual(I * data.v[i]);
    } else {
      data.v[i] = Motion::Zero();
      data.f[i] = I * data.a_gf[i];
    }
  }
  for (int i = model.nbodies() - 1; i > 0; --i) {
    const Body& b = model.bodies[i];
    out[b.idxV] = b.axis.dot(data.f[i].n);
    data.f[b.parent] += data.liMi[i].act(data.f[i]);
  }
  out.head<3>() = data.f[0].f;
  out.segment<3>(3) = data.f[0].n;
}

}  // namespace

const Eigen::VectorXd& rnea(const Model& model, Data& data, const Eigen::Ref<const ConfigVector>& q,
                            const Eigen::Ref<const TangentVector>& v, const Eigen::Ref<const TangentVector>& a) {
  rneaPass<true, true>(model, data, q, v, a, data.tau);
  return data.tau;
}

const Eigen::VectorXd& nonLinearEffects(const Model& model, Data& data, const Eigen::Ref<const ConfigVector>& q,
                                        const Eigen::Ref<const TangentVector>& v) {
  rneaPass<true, false>(model, data, q, v, v, data.nle);
  return data.nle;
}

const Eigen::VectorXd& gravityTerm(const Model& model, Data& data, const Eigen::Ref<const ConfigVector>& q) {
  rneaPass<false, false>(model, data, q, data.g, data.g, data.g);
  return data.g;
}

const Eigen::MatrixXd& crba(const Model& model, Data& data, const Eigen::Ref<const ConfigVector>& q) {
  detail::placements(model, data, q);
  data.kinematicsLevel = -1;
  Eigen::MatrixXd& M = data.M;
  for (int i = 0; i < model.nbodies(); ++i) data.Ycrb[i] = model.bodies[i].inertia;
  for (int i = model.nbodies() - 1; i > 0; --i) {
    const Body& b = model.bodies[i];
    // F = Ycrb_i S_i, carried up the chain: M(j, i) = S_jᵀ F in each ancestor's frame.
    Force F = data.Ycrb[i] * Motion(Vector3::Zero(), b.axis);
    M(b.idxV, b.idxV) = b.axis.dot(F.n);
    int j = i;
    while (model.bodies[j].parent > 0) {
      F = data.liMi[j].act(F);
      j = model.bodies[j].parent;
      const Body& bj = model.bodies[j];
      M(bj.idxV, b.idxV) = M(b.idxV, bj.idxV) = bj.axis.dot(F.n);
    }
    F = data.liMi[j].act(F);  // into the base frame
    M.block<3, 1>(0, b.idxV) = F.f;
    M.block<3, 1>(3, b.idxV) = F.n;
    M.block<1, 3>(b.idxV, 0) = F.f.transpose();
    M.block<1, 3>(b.idxV, 3) = F.n.transpose();
    data.Ycrb[b.parent] += data.Ycrb[i].transformedBy(data.liMi[i]);
  }
  M.topLeftCorner<6, 6>() = data.Ycrb[0].matrix();
  return M;
}

const Eigen::VectorXd& forwardDynamics(const Model& model, Data& data, const Eigen::Ref<const ConfigVector>& q,
                                       const Eigen::Ref<const TangentVector>& v,
                                       const Eigen::Ref<const TangentVector>& tau) {
  crba(model, data, q);
  nonLinearEffects(model, data, q, v);
  data.llt.compute(data.M);
  data.ddq = tau - data.nle;
  data.llt.solveInPlace(data.ddq);
  return data.ddq;
}

}  // namespace robot
