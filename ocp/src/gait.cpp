#include "ocp/gait.hpp"

#include <stdexcept>

namespace ocp {

GaitType parseGait(const std::string& name) {
  if (const auto gait = robot::config::findName<GaitType>(name)) return *gait;
  const std::string known = robot::config::names<GaitType>();
  if (name == "pace" || name == "bound") {
    throw std::invalid_argument("gait '" + name + "' is not offered: with this MPC and WBC the robot falls within a second "
                                "(measured); known: " + known);
  }
  throw std::invalid_argument("unknown gait '" + name + "' (known: " + known + ")");
}

GaitSchedule::GaitSchedule(GaitType type, int n) : type_(type) {
  if (n < 4 || n % 4 != 0) throw std::invalid_argument("GaitSchedule: nodes per period must be a positive multiple of 4");
  pattern_.assign(n, Contacts{true, true, true, true});
  enum { FL, FR, HL, HR };
  auto swing = [&](int from, int to, std::initializer_list<int> feet) {
    for (int k = from; k < to; ++k) {
      for (int f : feet) pattern_[k][f] = false;
    }
  };
  const int h = n / 2, q = n / 4;
  switch (type) {
    case GaitType::Static: break;
    case GaitType::Trot: swing(0, h, {FR, HL}), swing(h, n, {FL, HR}); break;
    case GaitType::Walk: swing(0, q, {FL}), swing(q, 2 * q, {HR}), swing(2 * q, 3 * q, {FR}), swing(3 * q, n, {HL}); break;
  }
}

int GaitSchedule::remainingStance(int foot, int k) const {
  int count = 0;
  while (count < nodesPerPeriod() && at(k + count)[foot]) ++count;
  return count;
}

int GaitSchedule::phaseLength(int foot, int k) const {
  const int n = nodesPerPeriod();
  auto raw = [&](int j) { return pattern_[((phase_ + j) % n + n) % n][foot]; };
  const bool state = raw(k);
  int before = 0, after = 0;
  while (before < n && raw(k - before - 1) == state) ++before;
  while (after < n && raw(k + after) == state) ++after;
  return std::min(n, before + after);
}

}  // namespace ocp
