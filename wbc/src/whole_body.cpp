#include "wbc/whole_body.hpp"

#include <cmath>

#include "robot/solo12.hpp"

namespace wbc {

using robot::Matrix3;
using robot::ReferenceFrame;

WholeBodyController::WholeBodyController(const robot::Model& model, const WbcConfig& config)
    : model_(model),
      config_(config),
      data_(model),
      feet_(robot::solo12::footFrameIds(model)),
      Jframe_(robot::Matrix6X::Zero(6, model.nv)) {
  config_.validate();
  if (model.nv != 18) throw std::invalid_argument("WholeBodyController: the model must have nv = 18 (Solo-12)");
}

void WholeBodyController::inverseKinematics(const Eigen::Ref<const robot::ConfigVector>& q,
                                            const Eigen::Ref<const robot::TangentVector>& v, const WbcInput& in) {
  const Eigen::Quaterniond quat(q[6], q[3], q[4], q[5]);
  const Matrix3 R = quat.toRotationMatrix();
  const Vector3 vLin = v.head<3>(), omega = v.segment<3>(3);
  const Vector3 vBase = R * vLin, omegaW = R * omega;
  const Vector3 baseDrift = R * omega.cross(vLin);  // d/dt (R v) − R v̇

  static const Eigen::Matrix<double, 18, 1> kZeroAcceleration = Eigen::Matrix<double, 18, 1>::Zero();
  robot::forwardKinematics(model_, data_, q, v, kZeroAcceleration);
  for (int i = 0; i < 4; ++i) {
    robot::frameJacobian(model_, data_, feet_[i], ReferenceFrame::LOCAL_WORLD_ALIGNED, Jframe_);
    Jfoot_[i] = Jframe_.topRows<3>();
    footPos_[i] = data_.oMf[feet_[i]].p;
    footVel_[i] = robot::frameVelocity(model_, data_, feet_[i], ReferenceFrame::LOCAL_WORLD_ALIGNED).v;
    footDrift_[i] = robot::frameClassicalAcceleration(model_, data_, feet_[i], ReferenceFrame::LOCAL_WORLD_ALIGNED).v;
  }

  const double kp = config_.kp, kd = config_.kd;
  J_.setZero();
  // (1) base linear velocity in W, to the horizontal reference (v*_x, v*_y, 0)
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  const Matrix3 Rz = Eigen::AngleAxisd(yaw, Vector3::UnitZ()).toRotationMatrix();
  const Vector3 vRef = Rz * Vector3(in.reference.vx, in.reference.vy, 0.0);
  J_.block<3, 3>(0, 0) = R;
  acc_.head<3>() = kd * (vRef - vBase) - baseDrift;
  vel_.head<3>() = vRef;
  // (2) base angular velocity in W: tilt to zero, yaw rate to the reference
  const Vector3 tilt = Rz * robot::log3(Rz.transpose() * R);
  J_.block<3, 3>(3, 3) = R;
  acc_.segment<2>(3) = -kp * tilt.head<2>() - kd * omegaW.head<2>();
  acc_[5] = kd * (in.reference.wz - omegaW.z());
  vel_.segment<3>(3) << 0.0, 0.0, in.reference.wz;
  // (3) swing feet relative to the base, (4) stance feet fixed in W
  for (int i = 0; i < 4; ++i) {
    const int r = 6 + 3 * i;
    J_.block<3, 18>(r, 0) = Jfoot_[i];
    if (in.contacts[i]) {
      acc_.segment<3>(r) = -kd * footVel_[i] - footDrift_[i];
      vel_.segment<3>(r).setZero();
    } else {
      J_.block<3, 3>(r, 0) -= R;
      // relative position and velocity errors: the base position cancels out of (p_des − p_b) − (p − p_b)
      acc_.segment<3>(r) = kp * (in.feetPosition[i] - footPos_[i]) + kd * (in.feetVelocity[i] - footVel_[i]) +
                           in.feetAcceleration[i] - (footDrift_[i] - baseDrift);
      vel_.segment<3>(r) = in.feetVelocity[i] - vBase;
    }
  }
  Eigen::Matrix<double, 18, 18> A = J_ * J_.transpose();
  A.diagonal().array() += config_.damping;
  ldlt_.compute(A);
  ddqIk_.noalias() = J_.transpose() * ldlt_.solve(acc_);
  out_.v.noalias() = (J_.transpose() * ldlt_.solve(vel_)).tail<12>();
  // Position corrections. Stance legs: the stacked solution for the tilt error with the stance feet
  // fixed (the legs level the body). Swing legs: their own 3 joints towards the foot target; the stacked
  // solution would add the base rotation that the (unactuated) base does not make, offsetting the swing
  // foot by the tilt times its lever arm.
  Eigen::Matrix<double, 18, 1> tiltError = Eigen::Matrix<double, 18, 1>::Zero();
  tiltError.segment<2>(3) = -tilt.head<2>();
  const Eigen::Matrix<double, 12, 1> stanceCorrection = (J_.transpose() * ldlt_.solve(tiltError)).tail<12>();
  out_.q = q.tail<12>();
  for (int i = 0; i < 4; ++i) {
    if (in.contacts[i]) {
      out_.q.segment<3>(3 * i) += stanceCorrection.segment<3>(3 * i);
      continue;
    }
    const Eigen::Matrix3d Jleg = Jfoot_[i].block<3, 3>(0, 6 + 3 * i);
    Eigen::Matrix3d A3 = Jleg.transpose() * Jleg;
    A3.diagonal().array() += config_.damping;
    out_.q.segment<3>(3 * i) += A3.ldlt().solve(Jleg.transpose() * (in.feetPosition[i] - footPos_[i]));
  }
}

void WholeBodyController::solveQp(const Eigen::Ref<const robot::ConfigVector>& q,
                                  const Eigen::Ref<const robot::TangentVector>& v, const WbcInput& in) {
  const Eigen::MatrixXd& M = robot::crba(model_, data_, q);
  const Eigen::VectorXd& b = robot::nonLinearEffects(model_, data_, q, v);
  const Eigen::VectorXd& g = robot::gravityTerm(model_, data_, q);
  int nc = 0;
  for (int i = 0; i < 4; ++i) {
    if (in.contacts[i]) stance_[nc++] = i;
  }
  Jc_.resize(3 * nc, 18);
  f0_.resize(3 * nc);
  for (int j = 0; j < nc; ++j) {
    Jc_.middleRows<3>(3 * j) = Jfoot_[stance_[j]];
    f0_.segment<3>(3 * j) = in.forces[stance_[j]];
  }
  for (auto& f : out_.compensation) f.setZero();
  if (config_.compensation && nc > 0) {  // f_comp = (J_c,uᵀ)† (C_u + M_ua q̈_a), damped
    Vector6 rhs = (b - g).head<6>() + M.topRightCorner<6, 12>() * ddqIk_.tail<12>();
    robot::Matrix6 AAt = Jc_.leftCols<6>().transpose() * Jc_.leftCols<6>();
    AAt.diagonal().array() += 1e-9;
    fcomp_.noalias() = Jc_.leftCols<6>() * AAt.ldlt().solve(rhs);
    for (int j = 0; j < nc; ++j) {
      out_.compensation[stance_[j]] = fcomp_.segment<3>(3 * j);
      f0_.segment<3>(3 * j) += fcomp_.segment<3>(3 * j);
    }
  }

  // x = [δq̈ (6); δf (3 nc)]
  const int n = 6 + 3 * nc;
  G_.setZero(n, n);
  G_.diagonal().head<6>().setConstant(2.0 * config_.baseWeight);
  G_.diagonal().tail(3 * nc).setConstant(2.0 * config_.forceWeight);
  g_.setZero(n);
  // M_uu δq̈ − J_c,uᵀ δf = J_c,uᵀ f0 − M_u q̈_IK − b_u
  E_.resize(n, 6);
  E_.topRows<6>() = M.topLeftCorner<6, 6>();
  E_.bottomRows(3 * nc) = -Jc_.leftCols<6>();
  e_.resize(6);
  e_.noalias() = Jc_.leftCols<6>().transpose() * f0_;
  e_.noalias() -= M.topRows<6>() * ddqIk_;
  e_ -= b.head<6>();
  // friction pyramid and f_z bounds on f0 + δf
  const double mu = config_.mu;
  C_.setZero(n, 6 * nc);
  c_.resize(6 * nc);
  for (int j = 0; j < nc; ++j) {
    const int o = 6 + 3 * j, k = 6 * j;
    const Vector3 f = f0_.segment<3>(3 * j);
    for (int axis = 0; axis < 2; ++axis) {
      for (int s = 0; s < 2; ++s) {  // μ f_z ∓ f_axis ≥ 0
        const double sign = s == 0 ? -1.0 : 1.0;
        const int col = k + 2 * axis + s;
        C_(o + axis, col) = sign;
        C_(o + 2, col) = mu;
        c_[col] = -(mu * f.z() + sign * f[axis]);
      }
    }
    C_(o + 2, k + 4) = 1.0;
    c_[k + 4] = -f.z();
    C_(o + 2, k + 5) = -1.0;
    c_[k + 5] = f.z() - config_.fzMax;
  }
  out_.qpStatus = qp_.solve(G_, g_, E_, e_, C_, c_);
  out_.qpIterations = qp_.iterations();
  out_.ddq = ddqIk_;
  fTotal_ = f0_;
  if (out_.qpStatus == QpStatus::Optimal) {
    out_.ddq.head<6>() += qp_.x().head<6>();
    fTotal_ += qp_.x().tail(3 * nc);
  }
  for (auto& f : out_.forces) f.setZero();
  for (int j = 0; j < nc; ++j) out_.forces[stance_[j]] = fTotal_.segment<3>(3 * j);
  // τ_ff: the actuated rows of M q̈ + b = J_cᵀ f
  out_.tau.noalias() = M.bottomRows<12>() * out_.ddq;
  out_.tau += b.tail<12>();
  out_.tau.noalias() -= Jc_.rightCols<12>().transpose() * fTotal_;
}

const WbcOutput& WholeBodyController::update(const Eigen::Ref<const robot::ConfigVector>& q,
                                             const Eigen::Ref<const robot::TangentVector>& v, const WbcInput& input) {
  inverseKinematics(q, v, input);
  solveQp(q, v, input);
  return out_;
}

}  // namespace wbc
