// Forward kinematics (placements, twists, spatial accelerations) and frame quantities.
#include "internal.hpp"

#include <stdexcept>

namespace robot {

Data::Data(const Model& model)
    : liMi(model.bodies.size()),
      oMi(model.bodies.size()),
      oMf(model.frames.size()),
      v(model.bodies.size()),
      a(model.bodies.size()),
      a_gf(model.bodies.size()),
      f(model.bodies.size()),
      Ycrb(model.bodies.size()),
      subtreeMass(model.bodies.size(), 0.0),
      subtreeCom(model.bodies.size(), Vector3::Zero()),
      tau(Eigen::VectorXd::Zero(model.nv)),
      nle(Eigen::VectorXd::Zero(model.nv)),
      g(Eigen::VectorXd::Zero(model.nv)),
      M(Eigen::MatrixXd::Zero(model.nv, model.nv)),
      ddq(Eigen::VectorXd::Zero(model.nv)),
      llt(model.nv),
      mass(model.mass),
      Jcom(Matrix3X::Zero(3, model.nv)) {}

namespace {

void updateFramePlacements(const Model& model, Data& data) {
  for (std::size_t k = 0; k < model.frames.size(); ++k) {
    const Frame& fr = model.frames[k];
    data.oMf[k] = fr.type == FrameType::Body ? data.oMi[fr.body] : data.oMi[fr.body] * fr.placement;
  }
}

void requireLevel(const Data& data, int level, const char* who) {
  if (data.kinematicsLevel < level) {
    static const char* const what[] = {"forwardKinematics(model, data, q)", "forwardKinematics(model, data, q, v)",
                                       "forwardKinematics(model, data, q, v, a)"};
    throw std::logic_error(std::string(who) + ": call " + what[level] + " first");
  }
}

// A frame quantity given in the frame itself (LOCAL), re-expressed as asked.
Motion express(const Data& data, int frameId, const Motion& inFrame, ReferenceFrame rf) {
  const SE3& oMf = data.oMf[frameId];
  switch (rf) {
    case ReferenceFrame::LOCAL: return inFrame;
    case ReferenceFrame::LOCAL_WORLD_ALIGNED: return {oMf.R * inFrame.v, oMf.R * inFrame.w};
    case ReferenceFrame::WORLD: return oMf.act(inFrame);
  }
  return inFrame;
}

}  // namespace

void forwardKinematics(const Model& model, Data& data, const Eigen::Ref<const ConfigVector>& q) {
  detail::placements(model, data, q);
  updateFramePlacements(model, data);
  data.kinematicsLevel = 0;
}

void forwardKinematics(const Model& model, Data& data, const Eigen::Ref<const ConfigVector>& q,
                       const Eigen::Ref<const TangentVector>& v) {
  detail::placements(model, data, q);
  data.v[0] = Motion(v.head<6>());
  for (int i = 1; i < model.nbodies(); ++i) {
    const Body& b = model.bodies[i];
    data.v[i] = data.liMi[i].actInv(data.v[b.parent]);
    data.v[i].w += b.axis * v[b.idxV];
  }
  updateFramePlacements(model, data);
  data.kinematicsLevel = 1;
}

void forwardKinematics(const Model& model, Data& data, const Eigen::Ref<const ConfigVector>& q,
                       const Eigen::Ref<const TangentVector>& v, const Eigen::Ref<const TangentVector>& a) {
  detail::placements(model, data, q);
  data.v[0] = Motion(v.head<6>());
  data.a[0] = Motion(a.head<6>());
  for (int i = 1; i < model.nbodies(); ++i) {
    const Body& b = model.bodies[i];
    const Vector3 sqd = b.axis * v[b.idxV];
    data.v[i] = data.liMi[i].actInv(data.v[b.parent]);
    data.a[i] = data.liMi[i].actInv(data.a[b.parent]);
    // a_i = X a_parent + S q̈ + v_i × S q̇, with v_i × (0, s) = (v × s, w × s)
    data.a[i].v += data.v[i].v.cross(sqd);
    data.a[i].w += b.axis * a[b.idxV] + data.v[i].w.cross(sqd);
    data.v[i].w += sqd;
  }
  updateFramePlacements(model, data);
  data.kinematicsLevel = 2;
}

Motion frameVelocity(const Model& model, const Data& data, int frameId, ReferenceFrame rf) {
  requireLevel(data, 1, "frameVelocity");
  const Frame& fr = model.frames[frameId];
  const Motion local = fr.placement.actInv(data.v[fr.body]);
  return express(data, frameId, local, rf);
}

Motion frameClassicalAcceleration(const Model& model, const Data& data, int frameId, ReferenceFrame rf) {
  requireLevel(data, 2, "frameClassicalAcceleration");
  if (rf == ReferenceFrame::WORLD) {
    throw std::invalid_argument("frameClassicalAcceleration: use LOCAL or LOCAL_WORLD_ALIGNED (a classical "
                                "acceleration is a property of a point, not of the world origin)");
  }
  const Frame& fr = model.frames[frameId];
  const Motion vf = fr.placement.actInv(data.v[fr.body]);
  Motion af = fr.placement.actInv(data.a[fr.body]);
  af.v += vf.w.cross(vf.v);  // spatial → classical: add ω × v
  return express(data, frameId, af, rf);
}

void frameJacobian(const Model& model, const Data& data, int frameId, ReferenceFrame rf, Eigen::Ref<Matrix6X> J) {
  requireLevel(data, 0, "frameJacobian");
  if (J.cols() != model.nv) throw std::invalid_argument("frameJacobian: J must have nv columns");
  const Frame& fr = model.frames[frameId];
  const SE3& oMf = data.oMf[frameId];
  // Build the LOCAL_WORLD_ALIGNED Jacobian: column = [ω_k × (p_f − p_k); ω_k].
  J.setZero();
  for (int i = fr.body; i > 0; i = model.bodies[i].parent) {
    const Body& b = model.bodies[i];
    const Vector3 w = data.oMi[i].R * b.axis;
    J.col(b.idxV).head<3>() = w.cross(oMf.p - data.oMi[i].p);
    J.col(b.idxV).tail<3>() = w;
  }
  const SE3& oM0 = data.oMi[0];
  J.block<3, 3>(0, 0) = oM0.R;
  J.block<3, 3>(0, 3) = -skew(oMf.p - oM0.p) * oM0.R;
  J.block<3, 3>(3, 3) = oM0.R;
  switch (rf) {
    case ReferenceFrame::LOCAL_WORLD_ALIGNED: break;
    case ReferenceFrame::WORLD:  // v_O = v_f + p_f × ω
      for (int k = 0; k < model.nv; ++k) J.col(k).head<3>() += oMf.p.cross(J.col(k).tail<3>());
      break;
    case ReferenceFrame::LOCAL:  // column-wise: a block product would allocate a temporary
      for (int k = 0; k < model.nv; ++k) {
        const Vector3 lin = oMf.R.transpose() * J.col(k).head<3>();
        const Vector3 ang = oMf.R.transpose() * J.col(k).tail<3>();
        J.col(k) << lin, ang;
      }
      break;
  }
}

}  // namespace robot
