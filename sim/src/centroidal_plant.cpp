// CVODE integration of the centroidal model. State y = [p (3), quaternion x y z w (4), v (3), ω_W (3)].
#include "sim/centroidal_plant.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <stdexcept>
#include <string>

namespace sim {

using robot::Matrix3;
using robot::Vector3;

struct CentroidalPlant::Cvode {
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  SUNNonlinearSolver nls = nullptr;
  void* mem = nullptr;
  ~Cvode() {
    if (mem) CVodeFree(&mem);
    if (nls) SUNNonlinSolFree(nls);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }
};

namespace {
void check(int flag, const char* what) {
  if (flag < 0) throw std::runtime_error(std::string("CentroidalPlant: ") + what + " failed with CVODE flag " + std::to_string(flag));
}
}  // namespace

CentroidalPlant::CentroidalPlant(double mass, const Matrix3& inertiaBody, const Vector3& gravity, double rtol,
                                 double atol)
    : mass_(mass), inertiaBody_(inertiaBody), inertiaBodyInverse_(inertiaBody.inverse()), gravity_(gravity),
      cvode_(std::make_unique<Cvode>()) {
  if (!(mass > 0.0) || !inertiaBody.allFinite()) throw std::invalid_argument("CentroidalPlant: mass and inertia must be positive and finite");
  Cvode& c = *cvode_;
  check(SUNContext_Create(nullptr, &c.ctx), "SUNContext_Create");
  c.y = N_VNew_Serial(13, c.ctx);
  if (!c.y) throw std::runtime_error("CentroidalPlant: N_VNew_Serial failed");
  N_VConst(0.0, c.y);
  NV_Ith_S(c.y, 6) = 1.0;
  c.mem = CVodeCreate(CV_ADAMS, c.ctx);
  if (!c.mem) throw std::runtime_error("CentroidalPlant: CVodeCreate failed");
  check(CVodeInit(c.mem, [](sunrealtype t, N_Vector y, N_Vector ydot, void* self) {
          return rhs(t, y, ydot, self);
        }, 0.0, c.y), "CVodeInit");
  check(CVodeSetUserData(c.mem, this), "CVodeSetUserData");
  check(CVodeSStolerances(c.mem, rtol, atol), "CVodeSStolerances");
  check(CVodeSetMaxNumSteps(c.mem, 100000), "CVodeSetMaxNumSteps");
  c.nls = SUNNonlinSol_FixedPoint(c.y, 0, c.ctx);
  check(CVodeSetNonlinearSolver(c.mem, c.nls), "CVodeSetNonlinearSolver");
  reset(State{});
}

CentroidalPlant::~CentroidalPlant() = default;

int CentroidalPlant::rhs(double, void* yv, void* ydotv, void* selfv) {
  const auto* self = static_cast<const CentroidalPlant*>(selfv);
  const double* y = NV_DATA_S(static_cast<N_Vector>(yv));
  double* yd = NV_DATA_S(static_cast<N_Vector>(ydotv));
  const Vector3 p(y[0], y[1], y[2]), v(y[7], y[8], y[9]), w(y[10], y[11], y[12]);
  const Eigen::Quaterniond quat(y[6], y[3], y[4], y[5]);
  const Matrix3 R = quat.normalized().toRotationMatrix();
  // q̇ = ½ (ω, 0) ⊗ q for ω in the world frame
  const Eigen::Quaterniond wq(0.0, w.x(), w.y(), w.z());
  const Eigen::Quaterniond qdot = wq * quat;
  const Matrix3 Iw = R * self->inertiaBody_ * R.transpose();
  const Matrix3 IwInv = R * self->inertiaBodyInverse_ * R.transpose();
  // Σ (rᵢ − p) × fᵢ = Σ rᵢ × fᵢ − p × Σ fᵢ
  const Vector3 torque = self->torqueAboutOrigin_ - p.cross(self->force_);
  const Vector3 wdot = IwInv * (torque - w.cross(Iw * w));
  const Vector3 vdot = self->force_ / self->mass_ + self->gravity_;
  yd[0] = v.x(), yd[1] = v.y(), yd[2] = v.z();
  yd[3] = 0.5 * qdot.x(), yd[4] = 0.5 * qdot.y(), yd[5] = 0.5 * qdot.z(), yd[6] = 0.5 * qdot.w();
  yd[7] = vdot.x(), yd[8] = vdot.y(), yd[9] = vdot.z();
  yd[10] = wdot.x(), yd[11] = wdot.y(), yd[12] = wdot.z();
  return 0;
}

void CentroidalPlant::reset(const State& s, double time) {
  state_ = s;
  time_ = time;
}

void CentroidalPlant::step(double dt, const Forces& forces, const Forces& points) {
  if (!(dt > 0.0)) throw std::invalid_argument("CentroidalPlant::step: dt must be positive");
  force_.setZero();
  torqueAboutOrigin_.setZero();
  for (int i = 0; i < 4; ++i) {
    if (!forces[i].allFinite() || !points[i].allFinite()) throw std::invalid_argument("CentroidalPlant::step: non-finite force or point");
    force_ += forces[i];
    torqueAboutOrigin_ += points[i].cross(forces[i]);
  }
  double* y = NV_DATA_S(cvode_->y);
  const Eigen::Quaterniond q(state_.R);
  for (int k = 0; k < 3; ++k) y[k] = state_.p[k], y[7 + k] = state_.v[k], y[10 + k] = state_.w[k];
  y[3] = q.x(), y[4] = q.y(), y[5] = q.z(), y[6] = q.w();
  check(CVodeReInit(cvode_->mem, time_, cvode_->y), "CVodeReInit");
  check(CVodeSetStopTime(cvode_->mem, time_ + dt), "CVodeSetStopTime");
  double reached = time_;
  check(CVode(cvode_->mem, time_ + dt, cvode_->y, &reached, CV_NORMAL), "CVode");
  time_ += dt;
  const Eigen::Quaterniond qn = Eigen::Quaterniond(y[6], y[3], y[4], y[5]).normalized();
  state_.p = Vector3(y[0], y[1], y[2]);
  state_.R = qn.toRotationMatrix();
  state_.v = Vector3(y[7], y[8], y[9]);
  state_.w = Vector3(y[10], y[11], y[12]);
}

Vector3 CentroidalPlant::angularMomentum() const {
  return state_.R * inertiaBody_ * state_.R.transpose() * state_.w;
}

}  // namespace sim
