// Configuration-space operations: the base lives on SE(3) (Pinocchio's free-flyer), joints on R.
#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>

#include "internal.hpp"

namespace robot {

SE3 basePlacement(const Eigen::Ref<const ConfigVector>& q) {
  const Eigen::Quaterniond quat(q[6], q[3], q[4], q[5]);
  return {quat.toRotationMatrix(), q.head<3>()};
}

namespace {

void setBase(Eigen::Ref<ConfigVector> q, const SE3& M) {
  Eigen::Quaterniond quat(M.R);
  quat.normalize();
  if (quat.w() < 0.0) quat.coeffs() *= -1.0;  // one representative of ±quat
  q.head<3>() = M.p;
  q.segment<4>(3) = quat.coeffs();  // Eigen stores (x, y, z, w)
}

}  // namespace

ConfigVector integrate(const Model& model, const Eigen::Ref<const ConfigVector>& q,
                       const Eigen::Ref<const TangentVector>& v) {
  ConfigVector out(model.nq);
  setBase(out, basePlacement(q) * exp6(v.head<6>()));
  out.tail(model.njoints()) = q.tail(model.njoints()) + v.tail(model.njoints());
  return out;
}

TangentVector difference(const Model& model, const Eigen::Ref<const ConfigVector>& q0,
                         const Eigen::Ref<const ConfigVector>& q1) {
  TangentVector out(model.nv);
  out.head<6>() = log6(basePlacement(q0).inverse() * basePlacement(q1));
  out.tail(model.njoints()) = q1.tail(model.njoints()) - q0.tail(model.njoints());
  return out;
}

Eigen::MatrixXd dIntegrate(const Model& model, const Eigen::Ref<const ConfigVector>&,
                           const Eigen::Ref<const TangentVector>& v, Argument arg) {
  Eigen::MatrixXd J = Eigen::MatrixXd::Identity(model.nv, model.nv);
  // M' = M exp(v): a perturbation of M by exp(δ) moves M' by exp(Ad(exp(-v)) δ); one of v by
  // Jexp6(v) δ.
  J.topLeftCorner<6, 6>() = arg == Argument::First ? exp6(-v.head<6>()).toActionMatrix() : Jexp6(v.head<6>());
  return J;
}

Eigen::MatrixXd dDifference(const Model& model, const Eigen::Ref<const ConfigVector>& q0,
                            const Eigen::Ref<const ConfigVector>& q1, Argument arg) {
  Eigen::MatrixXd J = Eigen::MatrixXd::Identity(model.nv, model.nv);
  const SE3 D = basePlacement(q0).inverse() * basePlacement(q1);
  if (arg == Argument::Second) {
    J.topLeftCorner<6, 6>() = Jlog6(D);
  } else {
    // log(exp(-δ) D) = log(D exp(-Ad(D⁻¹) δ)) ≈ log D - Jlog6(D) Ad(D⁻¹) δ
    J.topLeftCorner<6, 6>() = -Jlog6(D) * D.inverse().toActionMatrix();
    J.bottomRightCorner(model.njoints(), model.njoints()) *= -1.0;
  }
  return J;
}

void checkConfiguration(const Model& model, const Eigen::Ref<const ConfigVector>& q) {
  std::ostringstream err;
  if (q.size() != model.nq) {
    err << "configuration has " << q.size() << " entries, the model '" << model.name << "' needs nq = " << model.nq;
  } else if (!q.allFinite()) {
    for (int i = 0; i < q.size(); ++i) {
      if (!std::isfinite(q[i])) {
        err << "configuration entry q[" << i << "] is " << q[i];
        break;
      }
    }
  } else if (std::abs(q.segment<4>(3).norm() - 1.0) > 1e-6) {
    err << "configuration quaternion (x y z w) = (" << q.segment<4>(3).transpose() << ") has norm "
        << q.segment<4>(3).norm() << ", not 1";
  }
  if (!err.str().empty()) throw std::invalid_argument(err.str());
}

void checkTangent(const Model& model, const Eigen::Ref<const TangentVector>& v, const char* what) {
  std::ostringstream err;
  if (v.size() != model.nv) {
    err << what << " has " << v.size() << " entries, the model '" << model.name << "' needs nv = " << model.nv;
  } else {
    for (int i = 0; i < v.size(); ++i) {
      if (!std::isfinite(v[i])) {
        err << what << " entry [" << i << "] is " << v[i];
        break;
      }
    }
  }
  if (!err.str().empty()) throw std::invalid_argument(err.str());
}

ConfigVector randomConfiguration(const Model& model, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  ConfigVector q(model.nq);
  Eigen::Quaterniond quat(unit(rng), unit(rng), unit(rng), unit(rng));
  quat.normalize();
  q.head<3>() << unit(rng), unit(rng), unit(rng);
  q.segment<4>(3) = quat.coeffs();
  for (int j = 0; j < model.njoints(); ++j) {
    double lo = model.lowerPositionLimit[j], hi = model.upperPositionLimit[j];
    if (!std::isfinite(lo) || !std::isfinite(hi)) lo = -M_PI, hi = M_PI;
    q[7 + j] = lo + (hi - lo) * 0.5 * (unit(rng) + 1.0);
  }
  return q;
}

ConfigVector configuration(const Model& model, const Vector3& p, const Matrix3& R,
                           const Eigen::Ref<const Eigen::VectorXd>& qj) {
  if (qj.size() != model.njoints()) {
    throw std::invalid_argument("configuration: " + std::to_string(qj.size()) + " joint angles given, the model has " +
                                std::to_string(model.njoints()));
  }
  ConfigVector q(model.nq);
  setBase(q, SE3(R, p));
  q.tail(model.njoints()) = qj;
  return q;
}

}  // namespace robot
