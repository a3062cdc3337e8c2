#include "robot/interface.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace robot {

JointCommand JointCommand::damping(double kd) {
  JointCommand cmd;
  cmd.kd.setConstant(kd);
  return cmd;
}

JointVector pdTorques(const JointCommand& cmd, const JointVector& q, const JointVector& v, const JointVector& limit) {
  const JointVector tau = cmd.kp.cwiseProduct(cmd.q - q) + cmd.kd.cwiseProduct(cmd.v - v) + cmd.tau;
  return tau.cwiseMax(-limit).cwiseMin(limit);
}

void checkCommand(const JointCommand& cmd) {
  const std::pair<const char*, const JointVector*> fields[] = {
      {"q", &cmd.q}, {"v", &cmd.v}, {"tau", &cmd.tau}, {"kp", &cmd.kp}, {"kd", &cmd.kd}};
  for (const auto& [name, vec] : fields) {
    for (int j = 0; j < kActuatedJoints; ++j) {
      const double x = (*vec)[j];
      const bool gain = name[0] == 'k';
      if (!std::isfinite(x) || (gain && x < 0.0)) {
        std::ostringstream err;
        err << "joint command: " << name << "[" << j << "] = " << x << (gain ? " (gains must be finite and >= 0)" : "");
        throw std::invalid_argument(err.str());
      }
    }
  }
}

}  // namespace robot
