#pragma once
// The hardware abstraction the controller talks to: the same messages for the Bullet simulation and the
// real robot (or its network link).
#include "robot/spatial.hpp"

namespace robot {

inline constexpr int kActuatedJoints = 12;
using JointVector = Eigen::Matrix<double, kActuatedJoints, 1>;

/// One control tick of sensor readings; the controller reads nothing else of the robot.
/// Joint order FL, FR, HL, HR × HAA, HFE, KFE. The IMU frame has the base frame's axes, its origin at
/// (0.1163, 0, 0.02) in the base frame.
struct SensorData {
  double time = 0.0;                  ///< s since the start of the run
  JointVector q = JointVector::Zero();  ///< encoder angles (rad)
  JointVector v = JointVector::Zero();  ///< encoder rates (rad/s)
  Eigen::Quaterniond imuOrientation = Eigen::Quaterniond::Identity();  ///< R_WB as estimated by the IMU
  Vector3 gyro = Vector3::Zero();           ///< angular velocity of the base, base frame (rad/s)
  Vector3 accelerometer = Vector3::Zero();  ///< specific force a − g at the IMU point, base frame (m/s²)
};

/// What the motor boards execute until the next command, at every physics step / board cycle:
/// τ = Kp (q* − q) + Kd (v* − v) + τ_ff, saturated at the effort limit (N·m, rad, rad/s).
struct JointCommand {
  JointVector q = JointVector::Zero();
  JointVector v = JointVector::Zero();
  JointVector tau = JointVector::Zero();
  JointVector kp = JointVector::Zero();
  JointVector kd = JointVector::Zero();

  /// The safety mode: no stiffness, no feed-forward, viscous damping kd.
  static JointCommand damping(double kd);
};

/// The motor-board law above, saturated at ±limit.
JointVector pdTorques(const JointCommand& cmd, const JointVector& q, const JointVector& v, const JointVector& limit);

/// Throws std::invalid_argument naming the field and joint for a NaN or infinite entry or a negative gain.
void checkCommand(const JointCommand& cmd);

/// The robot, seen from the controller: read the sensors, send a command, once per control period.
/// A simulation advances by one control period in send(); hardware returns at once and the next read()
/// waits for the next sensor packet. The controller code is the same for both.
class RobotInterface {
 public:
  virtual ~RobotInterface() = default;
  /// The latest sensor readings.
  virtual const SensorData& read() = 0;
  /// The command for the next control period (validated with checkCommand).
  virtual void send(const JointCommand& cmd) = 0;
  /// Control period (s).
  virtual double controlPeriod() const = 0;
};

}  // namespace robot
