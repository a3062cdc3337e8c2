// Exponential/logarithm maps of SO(3) and SE(3) and their right Jacobians, from the closed forms
// (Barfoot, "State Estimation for Robotics", §7.1), with Taylor series near zero angle.
#include "robot/spatial.hpp"

#include <cmath>

namespace robot {
namespace {

constexpr double kSmallAngle = 1e-4;

// Coefficients of the SO(3) series, as functions of θ = |φ|.
struct So3Coefficients {
  double a;  // sin θ / θ
  double b;  // (1 - cos θ) / θ²
  double c;  // (θ - sin θ) / θ³
};

So3Coefficients so3Coefficients(double theta) {
  if (theta < kSmallAngle) {
    const double t2 = theta * theta;
    return {1.0 - t2 / 6.0, 0.5 - t2 / 24.0, 1.0 / 6.0 - t2 / 120.0};
  }
  const double s = std::sin(theta), co = std::cos(theta);
  return {s / theta, (1.0 - co) / (theta * theta), (theta - s) / (theta * theta * theta)};
}

// Left Jacobian of SO(3): J_l(φ) = I + b [φ]× + c [φ]×²; J_r(φ) = J_l(-φ).
Matrix3 leftJacobian3(const Vector3& phi) {
  const So3Coefficients k = so3Coefficients(phi.norm());
  const Matrix3 P = skew(phi);
  return Matrix3::Identity() + k.b * P + k.c * P * P;
}

// Inverse of the left Jacobian of SO(3): I - ½[φ]× + e [φ]×², e = 1/θ² - cot(θ/2)/(2θ).
Matrix3 leftJacobian3Inverse(const Vector3& phi) {
  const double theta = phi.norm();
  double e;
  if (theta < kSmallAngle) {
    e = 1.0 / 12.0 + theta * theta / 720.0;
  } else {
    e = 1.0 / (theta * theta) - 1.0 / (2.0 * theta * std::tan(0.5 * theta));
  }
  const Matrix3 P = skew(phi);
  return Matrix3::Identity() - 0.5 * P + e * P * P;
}

// Barfoot's Q(ρ, φ), the off-diagonal block of the left Jacobian of SE(3).
Matrix3 leftQ(const Vector3& rho, const Vector3& phi) {
  const double theta = phi.norm();
  double c1, c2, c3;
  if (theta < kSmallAngle) {
    const double t2 = theta * theta;
    c1 = 1.0 / 6.0 - t2 / 120.0;
    c2 = 1.0 / 24.0 - t2 / 720.0;
    c3 = 1.0 / 120.0 - t2 / 2520.0;
  } else {
    const double s = std::sin(theta), co = std::cos(theta);
    const double t2 = theta * theta, t3 = t2 * theta, t4 = t2 * t2, t5 = t4 * theta;
    c1 = (theta - s) / t3;
    c2 = (t2 + 2.0 * co - 2.0) / (2.0 * t4);
    c3 = (2.0 * theta - 3.0 * s + theta * co) / (2.0 * t5);
  }
  const Matrix3 P = skew(phi), Rho = skew(rho);
  const Matrix3 PR = P * Rho, RP = Rho * P, PRP = PR * P;
  return 0.5 * Rho + c1 * (PR + RP + PRP) + c2 * (P * PR + RP * P - 3.0 * PRP) + c3 * (PRP * P + P * PRP);
}

}  // namespace

Matrix3 exp3(const Vector3& phi) {
  const So3Coefficients k = so3Coefficients(phi.norm());
  const Matrix3 P = skew(phi);
  return Matrix3::Identity() + k.a * P + k.b * P * P;
}

Vector3 log3(const Matrix3& R) {
  const Eigen::AngleAxisd aa(R);
  double angle = aa.angle();
  Vector3 axis = aa.axis();
  if (angle > M_PI) {  // Eigen returns an angle in [0, 2π): map it to [0, π]
    angle = 2.0 * M_PI - angle;
    axis = -axis;
  }
  return angle * axis;
}

Matrix3 Jexp3(const Vector3& phi) { return leftJacobian3(-phi); }

Matrix3 Jlog3(const Vector3& phi) { return leftJacobian3Inverse(-phi); }

SE3 exp6(const Vector6& xi) {
  const Vector3 rho = xi.head<3>(), phi = xi.tail<3>();
  return {exp3(phi), leftJacobian3(phi) * rho};
}

Vector6 log6(const SE3& M) {
  const Vector3 phi = log3(M.R);
  Vector6 xi;
  xi << leftJacobian3Inverse(phi) * M.p, phi;
  return xi;
}

Matrix6 Jexp6(const Vector6& xi) {
  const Vector3 rho = xi.head<3>(), phi = xi.tail<3>();
  const Matrix3 Jr = leftJacobian3(-phi);
  Matrix6 J;
  J.topLeftCorner<3, 3>() = Jr;
  J.topRightCorner<3, 3>() = leftQ(-rho, -phi);
  J.bottomLeftCorner<3, 3>().setZero();
  J.bottomRightCorner<3, 3>() = Jr;
  return J;
}

Matrix6 Jlog6(const SE3& M) {
  const Vector6 xi = log6(M);
  const Vector3 rho = xi.head<3>(), phi = xi.tail<3>();
  const Matrix3 JrInv = leftJacobian3Inverse(-phi);
  Matrix6 J;
  J.topLeftCorner<3, 3>() = JrInv;
  J.topRightCorner<3, 3>() = -JrInv * leftQ(-rho, -phi) * JrInv;
  J.bottomLeftCorner<3, 3>().setZero();
  J.bottomRightCorner<3, 3>() = JrInv;
  return J;
}

}  // namespace robot
