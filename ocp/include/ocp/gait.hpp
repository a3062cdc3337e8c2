#pragma once
#include <string>
#include <vector>

#include "ocp/types.hpp"
#include "robot/config.hpp"

namespace ocp {

/// The gaits offered: each walks the shipped scenarios in Bullet (tests/experiments). Pace and bound
/// are not offered: with this MPC and WBC the robot fell within 0.6–0.9 s of the forward scenario.
enum class GaitType { Static, Trot, Walk };
/// "static", "trot", "walk"; throws std::invalid_argument naming the value ("pace" and "bound" with why).
GaitType parseGait(const std::string& name);

/// A periodic contact pattern of `nodesPerPeriod` MPC nodes (FL, FR, HL, HR), rolled one node per MPC
/// update. Trot: FL+HR in stance for the first half period, then FR+HL; walk: one foot in swing per
/// quarter (FL, HR, FR, HL); static: all four in stance (standing only: no foot ever moves).
class GaitSchedule {
 public:
  explicit GaitSchedule(GaitType type, int nodesPerPeriod = 24);
  /// Contacts k nodes after the current one (any k ≥ 0: the pattern repeats).
  Contacts at(int k) const { return pattern_[(phase_ + k) % pattern_.size()]; }
  void roll() { phase_ = (phase_ + 1) % static_cast<int>(pattern_.size()); }
  int phase() const { return phase_; }
  int nodesPerPeriod() const { return static_cast<int>(pattern_.size()); }
  GaitType type() const { return type_; }
  /// Nodes foot i stays in stance from node k on (0 if it is in swing at k); at most one period.
  int remainingStance(int foot, int k) const;
  /// Length of foot i's stance (or swing) phase containing node k, in nodes.
  int phaseLength(int foot, int k) const;

 private:
  GaitType type_;
  std::vector<Contacts> pattern_;
  int phase_ = 0;
};

}  // namespace ocp

template <>
struct robot::config::EnumNames<ocp::GaitType> {
  static constexpr std::pair<ocp::GaitType, const char*> table[] = {
      {ocp::GaitType::Static, "static"}, {ocp::GaitType::Trot, "trot"}, {ocp::GaitType::Walk, "walk"}};
};
