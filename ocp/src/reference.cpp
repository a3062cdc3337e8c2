#include "ocp/reference.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ocp {

VelocityProfile::VelocityProfile(std::vector<Knot> knots) : knots_(std::move(knots)) {
  if (knots_.empty()) throw std::invalid_argument("VelocityProfile: no knots");
  for (std::size_t i = 0; i < knots_.size(); ++i) {
    const Knot& k = knots_[i];
    if (!std::isfinite(k.t) || !std::isfinite(k.vx) || !std::isfinite(k.vy) || !std::isfinite(k.wz)) {
      throw std::invalid_argument("VelocityProfile: knot " + std::to_string(i) + " has a non-finite value");
    }
    if (i > 0 && !(k.t > knots_[i - 1].t)) {
      throw std::invalid_argument("VelocityProfile: knot times must increase (knot " + std::to_string(i) + " at t = " +
                                  std::to_string(knots_[i].t) + ")");
    }
  }
}

VelocityProfile VelocityProfile::named(const std::string& name) {
  std::vector<Knot> k;
  if (name == "forward") {
    const double t[] = {0, 1, 2, 3, 4, 6, 7, 8, 9}, vx[] = {0, 0, 0.25, 0.5, 0.8, 0.8, 0.5, 0.25, 0};
    for (int i = 0; i < 9; ++i) k.push_back({t[i], vx[i], 0.0, 0.0});
  } else if (name == "s-curve") {
    const double t[] = {0, 1, 3, 4, 6, 7, 9, 10, 11}, vx[] = {0, 0.25, 0.5, 0.5, 0.5, 0.5, 0.5, 0.25, 0},
                 wz[] = {0, 0.8, -0.8, -0.8, 0.8, 0.8, -0.8, 0, 0};
    for (int i = 0; i < 9; ++i) k.push_back({t[i], vx[i], 0.0, wz[i]});
  } else if (name == "stand") {
    k = {{0, 0, 0, 0}, {5, 0, 0, 0}};
  } else if (name == "turn") {  // in place at 1 rad/s for 19 s: three revolutions, the heading through ±π
    k = {{0, 0, 0, 0}, {1, 0, 0, 1.0}, {20, 0, 0, 1.0}, {21, 0, 0, 0}};
  } else {
    throw std::invalid_argument("unknown scenario '" + name + "' (known: forward, s-curve, stand, turn)");
  }
  return VelocityProfile(k);
}

Twist2d VelocityProfile::at(double t) const {
  if (t <= knots_.front().t) return {knots_.front().vx, knots_.front().vy, knots_.front().wz};
  if (t >= knots_.back().t) return {knots_.back().vx, knots_.back().vy, knots_.back().wz};
  const auto hi = std::upper_bound(knots_.begin(), knots_.end(), t, [](double x, const Knot& k) { return x < k.t; });
  const Knot& b = *hi;
  const Knot& a = *(hi - 1);
  const double s = (t - a.t) / (b.t - a.t), w = s * s * (3.0 - 2.0 * s);
  return {a.vx + (b.vx - a.vx) * w, a.vy + (b.vy - a.vy) * w, a.wz + (b.wz - a.wz) * w};
}

Eigen::Vector3d integrateTwist(const Twist2d& v, double t) {
  const double a = v.wz * t;
  if (std::abs(v.wz) < 1e-9) return {v.vx * t, v.vy * t, a};
  const double s = std::sin(a), c = std::cos(a);
  return {(v.vx * s + v.vy * (c - 1.0)) / v.wz, (v.vx * (1.0 - c) + v.vy * s) / v.wz, a};
}

void planReference(const Vector3& p0, double yaw0, const Twist2d& v, double height, double dt, int N,
                   std::vector<Vector12>& xref) {
  xref.resize(N + 1);
  const double c0 = std::cos(yaw0), s0 = std::sin(yaw0);
  for (int k = 0; k <= N; ++k) {
    const Eigen::Vector3d d = integrateTwist(v, k * dt);
    const double yaw = yaw0 + d.z(), c = std::cos(yaw), s = std::sin(yaw);
    Vector12& x = xref[k];
    x.setZero();
    x[0] = p0.x() + c0 * d.x() - s0 * d.y();
    x[1] = p0.y() + s0 * d.x() + c0 * d.y();
    x[2] = height;
    x[5] = yaw;
    x[6] = c * v.vx - s * v.vy;
    x[7] = s * v.vx + c * v.vy;
    x[11] = v.wz;
  }
}

void planReference(const VelocityProfile& profile, const Vector3& p0, double yaw0, double height, double dt, int N,
                   std::vector<Vector12>& xref) {
  xref.resize(N + 1);
  Vector3 p = p0;
  double yaw = yaw0;
  for (int k = 0; k <= N; ++k) {
    const Twist2d v = profile.at(k * dt);
    const double c = std::cos(yaw), s = std::sin(yaw);
    Vector12& x = xref[k];
    x.setZero();
    x << p.x(), p.y(), height, 0, 0, yaw, c * v.vx - s * v.vy, s * v.vx + c * v.vy, 0, 0, 0, v.wz;
    const Eigen::Vector3d d = integrateTwist(v, dt);
    p.x() += c * d.x() - s * d.y();
    p.y() += s * d.x() + c * d.y();
    yaw += d.z();
  }
}

void planFootholds(const OcpConfig& config, const RobotConstants& robot, const GaitSchedule& gait,
                   const std::vector<Vector12>& xref, const std::array<Vector3, kFeet>& currentFeet,
                   const Vector3& velocity, const Twist2d& vref, double height,
                   std::vector<std::array<Vector3, kFeet>>& footholds, bool referenceAsMeasured) {
  const int N = static_cast<int>(xref.size()) - 1;
  footholds.resize(N + 1);
  const double yaw0 = xref[0][5];
  for (int i = 0; i < kFeet; ++i) {
    Vector3 current = currentFeet[i];
    for (int k = 0; k <= N; ++k) {
      const bool stance = gait.at(k)[i];
      const bool touchdown = stance && (k == 0 ? false : !gait.at(k - 1)[i]);
      if (k == 0 && !stance) current = Vector3(NAN, NAN, NAN);  // set at the next touchdown
      if (touchdown) {
        const Vector12& x = xref[k];
        const double yaw = x[5], c = std::cos(yaw - yaw0), s = std::sin(yaw - yaw0);
        // measured and reference velocities, horizontal, turned with the reference heading
        const Eigen::Vector2d vr(x[6], x[7]);
        const Eigen::Vector2d vm = referenceAsMeasured ? vr
                                                       : Eigen::Vector2d(c * velocity.x() - s * velocity.y(),
                                                                         s * velocity.x() + c * velocity.y());
        const bool paper = config.heuristic == Heuristic::Paper;
        const double T = gait.phaseLength(i, paper ? k - 1 : k) * config.dt;  // swing before / stance from k
        const double wz = referenceAsMeasured ? x[11] : vref.wz;
        const Eigen::Vector2d cross(vm.y() * wz, -vm.x() * wz);  // v × ω*, horizontal part
        Eigen::Vector2d offset = 0.5 * T * vm + config.heuristicGain * (vm - vr) +
                                 (paper ? 1.0 : 0.5) * std::sqrt(height / robot.gravity) * cross;
        offset = offset.cwiseMax(-config.heuristicClamp).cwiseMin(config.heuristicClamp);
        const double cy = std::cos(yaw), sy = std::sin(yaw);
        const Vector3& sh = robot.shoulders[i];
        const Eigen::Vector2d shoulder(x[0] + cy * sh.x() - sy * sh.y(), x[1] + sy * sh.x() + cy * sh.y());
        current = Vector3(shoulder.x() + offset.x(), shoulder.y() + offset.y(), config.footholdHeight);
      }
      footholds[k][i] = current;
    }
    // swing nodes before the first touchdown show the coming foothold
    for (int k = N; k >= 0; --k) {
      if (std::isnan(footholds[k][i].x()) && k < N) footholds[k][i] = footholds[k + 1][i];
    }
    for (int k = 0; k <= N; ++k) {
      if (std::isnan(footholds[k][i].x())) footholds[k][i] = currentFeet[i];  // no touchdown in the horizon
    }
  }
}

}  // namespace ocp
