#include "wbc/swing.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace wbc {

Quintic Quintic::connect(double p0, double v0, double a0, double p1, double D) {
  // c0..c2 from the start; c3..c5 from p(D) = p1, p'(D) = p''(D) = 0.
  Quintic q;
  const double d = p1 - p0, D2 = D * D, D3 = D2 * D;
  q.c << p0, v0, 0.5 * a0, (20.0 * d - 12.0 * v0 * D - 3.0 * a0 * D2) / (2.0 * D3),
      (-30.0 * d + 16.0 * v0 * D + 3.0 * a0 * D2) / (2.0 * D3 * D), (12.0 * d - 6.0 * v0 * D - a0 * D2) / (2.0 * D3 * D2);
  return q;
}

double Quintic::position(double t) const {
  return c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * (c[4] + t * c[5]))));
}
double Quintic::velocity(double t) const {
  return c[1] + t * (2.0 * c[2] + t * (3.0 * c[3] + t * (4.0 * c[4] + t * 5.0 * c[5])));
}
double Quintic::acceleration(double t) const {
  return 2.0 * c[2] + t * (6.0 * c[3] + t * (12.0 * c[4] + t * 20.0 * c[5]));
}

void SwingTrajectory::start(const Eigen::Vector3d& p0, double duration) {
  if (!(duration > 0.0)) throw std::invalid_argument("SwingTrajectory: the swing duration must be positive");
  T_ = duration;
  z0_ = p0.z();
  planStart_ = stateTime_ = 0.0;
  p_ = p0;
  v_.setZero();
  a_.setZero();
  x_ = Quintic::connect(p0.x(), 0.0, 0.0, p0.x(), T_);
  y_ = Quintic::connect(p0.y(), 0.0, 0.0, p0.y(), T_);
}

void SwingTrajectory::update(double t, const Eigen::Vector2d& target) {
  if (t < 0.0 || t > T_ + 1e-9) {
    throw std::invalid_argument("SwingTrajectory: t = " + std::to_string(t) + " outside the swing [0, " + std::to_string(T_) + "]");
  }
  // re-planned (before the freeze) from the commanded state of the last tick towards the target, then
  // evaluated at t: position, velocity and acceleration stay continuous, and a fixed target gives the
  // lift-off quintic
  if (T_ - stateTime_ > freeze_ + 1e-9) {
    x_ = Quintic::connect(p_.x(), v_.x(), a_.x(), target.x(), T_ - stateTime_);
    y_ = Quintic::connect(p_.y(), v_.y(), a_.y(), target.y(), T_ - stateTime_);
    planStart_ = stateTime_;
  }
  const double tau = t - planStart_;
  p_.x() = x_.position(tau), v_.x() = x_.velocity(tau), a_.x() = x_.acceleration(tau);
  p_.y() = y_.position(tau), v_.y() = y_.velocity(tau), a_.y() = y_.acceleration(tau);
  stateTime_ = t;
  // z = z0 + h s(t), s = t³ (T − t)³ / (T/2)⁶
  const double k = apex_ / std::pow(0.5 * T_, 6), u = T_ - t;
  p_.z() = z0_ + k * t * t * t * u * u * u;
  v_.z() = k * (3.0 * t * t * u * u * u - 3.0 * t * t * t * u * u);
  a_.z() = k * (6.0 * t * u * u * u - 18.0 * t * t * u * u + 6.0 * t * t * t * u);
}

}  // namespace wbc
