#pragma once
// Swing-foot trajectories of the paper's §III: x, y by a 5th-order polynomial re-planned every tick from
// the current commanded position, velocity and acceleration to the target (zero final velocity and
// acceleration), frozen for the last `freeze` seconds of the swing; z(t) = h t³ (T − t)³ / (T/2)⁶.
#include <Eigen/Core>

namespace wbc {

/// A quintic p(τ) = Σ cₖ τᵏ over [0, D] from (p0, v0, a0) to (p1, 0, 0).
struct Quintic {
  Eigen::Matrix<double, 6, 1> c = Eigen::Matrix<double, 6, 1>::Zero();
  static Quintic connect(double p0, double v0, double a0, double p1, double duration);
  double position(double tau) const;
  double velocity(double tau) const;
  double acceleration(double tau) const;
};

/// One foot's swing. World frame (m, s). Call start() at lift-off, then update() every control tick.
class SwingTrajectory {
 public:
  explicit SwingTrajectory(double apex = 0.05, double freeze = 0.04) : apex_(apex), freeze_(freeze) {}
  /// Lift-off at `p0` (the foot's position), a swing of `duration` s.
  void start(const Eigen::Vector3d& p0, double duration);
  /// The commanded foot state `t` s after lift-off, re-planned towards `target` (x, y) unless within the
  /// last `freeze` s of the swing. Throws std::invalid_argument for t outside [0, duration].
  void update(double t, const Eigen::Vector2d& target);
  const Eigen::Vector3d& position() const { return p_; }
  const Eigen::Vector3d& velocity() const { return v_; }
  const Eigen::Vector3d& acceleration() const { return a_; }
  double duration() const { return T_; }

 private:
  double apex_, freeze_;
  double T_ = 0.0, z0_ = 0.0;
  double planStart_ = 0.0;  // start time of the current x, y polynomials (since lift-off)
  double stateTime_ = 0.0;  // time of the commanded state p_, v_, a_
  Quintic x_, y_;
  Eigen::Vector3d p_ = Eigen::Vector3d::Zero(), v_ = Eigen::Vector3d::Zero(), a_ = Eigen::Vector3d::Zero();
};

}  // namespace wbc
