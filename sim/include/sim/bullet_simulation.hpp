#pragma once
#include <array>
#include <memory>

#include "robot/algorithms.hpp"
#include "robot/interface.hpp"
#include "sim/config.hpp"

namespace sim {

/// What only a simulation knows, for evaluation (the controller never reads it).
struct GroundTruth {
  robot::ConfigVector q;    ///< 19: base pose in W (base_link origin), joints
  robot::TangentVector v;   ///< 18: base twist in the base frame (the model's convention), joint rates
  std::array<robot::Vector3, 4> footForces{robot::Vector3::Zero(), robot::Vector3::Zero(), robot::Vector3::Zero(),
                                           robot::Vector3::Zero()};  ///< ground reaction on each foot, W (N), mean over the last control period
  std::array<bool, 4> footContact{};           ///< foot touched the ground during the last control period
  robot::JointVector torques = robot::JointVector::Zero();  ///< joint torques applied in the last physics step (N·m)
};

/// The Solo-12 in a Bullet btMultiBodyDynamicsWorld (double precision), built from a robot::Model: one
/// Bullet link per model body (frame at the body's CoM, principal axes), the model's collision shapes, joint
/// limits as Bullet limit constraints, a ground plane. Physics steps of control_period / substeps; at
/// every step the motor-board PD of the last command is evaluated on the current joint state and
/// saturated at the URDF effort limit. Bullet's defaults that would falsify the model are removed (link
/// damping 0, no 100 rad/s velocity clamp, no 60 Hz internal stepping).
class BulletSimulation final : public robot::RobotInterface {
 public:
  BulletSimulation(const robot::Model& model, const SimConfig& config);
  ~BulletSimulation() override;
  BulletSimulation(const BulletSimulation&) = delete;
  BulletSimulation& operator=(const BulletSimulation&) = delete;

  const robot::SensorData& read() override;
  /// Holds `cmd` for one control period (substeps physics steps). Throws std::invalid_argument on a
  /// NaN or negative-gain command (nothing is simulated then).
  void send(const robot::JointCommand& cmd) override;
  double controlPeriod() const override;

  double time() const;
  const GroundTruth& groundTruth() const;
  const SimConfig& config() const;
  const robot::Model& model() const;

  /// Puts the robot in state (q, v) (base pose and twist in the model's convention), no contact forces.
  void setState(const robot::ConfigVector& q, const robot::TangentVector& v);
  /// Bullet's own forward dynamics (its articulated-body algorithm, gravity on, no contact) at (q, v) with
  /// joint torques tau: q̈ in the model's convention. Leaves the robot at (q, v). For cross-checks.
  robot::TangentVector forwardDynamics(const robot::ConfigVector& q, const robot::TangentVector& v,
                                       const robot::JointVector& tau);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sim
