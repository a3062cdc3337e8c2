#pragma once
#include <array>
#include <memory>

#include "robot/spatial.hpp"

namespace sim {

/// The continuous centroidal model (the paper's eq. 10, with the gyroscopic term the MPCs drop):
///   m p̈ = Σ fᵢ + m g,    d/dt (I_W ω) = I_W ω̇ + ω × (I_W ω) = Σ (rᵢ − p) × fᵢ,    I_W = R I_B Rᵀ,
/// p the CoM in W, R the base orientation, ω its angular velocity in W, I_B the composite inertia about the
/// CoM in the base frame. Integrated by CVODE (Adams, fixed-point iteration, error-controlled) with the
/// forces fᵢ at the points rᵢ (W) held over each interval, re-initialised at each interval since the
/// forces jump there. A reference plant for MPC studies, not a fast integrator.
class CentroidalPlant {
 public:
  struct State {
    robot::Vector3 p = robot::Vector3::Zero();   ///< CoM (m)
    robot::Matrix3 R = robot::Matrix3::Identity();  ///< base orientation R_WB
    robot::Vector3 v = robot::Vector3::Zero();   ///< CoM velocity (m/s)
    robot::Vector3 w = robot::Vector3::Zero();   ///< angular velocity in W (rad/s)
  };
  using Forces = std::array<robot::Vector3, 4>;

  CentroidalPlant(double mass, const robot::Matrix3& inertiaBody, const robot::Vector3& gravity,
                  double relativeTolerance = 1e-8, double absoluteTolerance = 1e-10);
  ~CentroidalPlant();
  CentroidalPlant(const CentroidalPlant&) = delete;
  CentroidalPlant& operator=(const CentroidalPlant&) = delete;

  void reset(const State& state, double time = 0.0);
  /// Advances by dt (s) under forces (N, W) applied at points (m, W), constant over the interval.
  /// Throws std::runtime_error with CVODE's flag if the integration fails.
  void step(double dt, const Forces& forces, const Forces& points);
  const State& state() const { return state_; }
  double time() const { return time_; }
  /// Angular momentum about the CoM, I_W ω (W), and linear momentum m v.
  robot::Vector3 angularMomentum() const;
  robot::Vector3 linearMomentum() const { return mass_ * state_.v; }

 private:
  static int rhs(double t, void* y, void* ydot, void* self);  // CVODE right-hand side
  struct Cvode;
  double mass_;
  robot::Matrix3 inertiaBody_, inertiaBodyInverse_;
  robot::Vector3 gravity_;
  State state_;
  double time_ = 0.0;
  robot::Vector3 force_ = robot::Vector3::Zero(), torqueAboutOrigin_ = robot::Vector3::Zero();
  std::unique_ptr<Cvode> cvode_;
};

}  // namespace sim
