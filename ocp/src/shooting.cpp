#include "ocp/shooting.hpp"

namespace ocp {

void CentroidalRunningModel::calc(ActionData& d, const Eigen::Ref<const StateVector>& x,
                                  const Eigen::Ref<const ControlVector>& u) const {
  f_.dynamics(node_, x, u, d.next);
  d.cost = f_.trackingCost(node_, x, nullptr, nullptr) + f_.forceCost(node_, u, nullptr, nullptr) +
           f_.footholdCost(node_, x, nullptr, nullptr) + f_.frictionPenalty(node_, u, nullptr, nullptr) +
           f_.kinematicPenalty(node_, x, nullptr, nullptr);
}

void CentroidalRunningModel::calcDiff(ActionData& d, const Eigen::Ref<const StateVector>& x,
                                      const Eigen::Ref<const ControlVector>& u) const {
  f_.dynamicsDerivatives(node_, x, u, d.Fx, d.Fu);
  d.Lx.setZero();
  d.Lu.setZero();
  d.Lxx.setZero();
  d.Lux.setZero();
  d.Luu.setZero();
  f_.trackingCost(node_, x, &d.Lx, &d.Lxx);
  f_.forceCost(node_, u, &d.Lu, &d.Luu);
  f_.footholdCost(node_, x, &d.Lx, &d.Lxx);
  f_.frictionPenalty(node_, u, &d.Lu, &d.Luu);
  f_.kinematicPenalty(node_, x, &d.Lx, &d.Lxx);
}

void CentroidalTerminalModel::calc(ActionData& d, const Eigen::Ref<const StateVector>& x,
                                   const Eigen::Ref<const ControlVector>&) const {
  d.next = x;
  d.cost = f_.trackingCost(node_, x, nullptr, nullptr) + f_.footholdCost(node_, x, nullptr, nullptr) +
           f_.kinematicPenalty(node_, x, nullptr, nullptr);
}

void CentroidalTerminalModel::calcDiff(ActionData& d, const Eigen::Ref<const StateVector>& x,
                                       const Eigen::Ref<const ControlVector>&) const {
  d.Lx.setZero();
  d.Lxx.setZero();
  f_.trackingCost(node_, x, &d.Lx, &d.Lxx);
  f_.footholdCost(node_, x, &d.Lx, &d.Lxx);
  f_.kinematicPenalty(node_, x, &d.Lx, &d.Lxx);
}

void StepModel::calc(ActionData& d, const Eigen::Ref<const StateVector>& x, const Eigen::Ref<const ControlVector>& u) const {
  f_.stepDynamics(step_, x, u, d.next);
  d.cost = 0.0;
}

void StepModel::calcDiff(ActionData& d, const Eigen::Ref<const StateVector>&, const Eigen::Ref<const ControlVector>&) const {
  f_.stepDerivatives(step_, d.Fx, d.Fu);
  d.Lx.setZero();
  d.Lu.setZero();
  d.Lxx.setZero();
  d.Lux.setZero();
  d.Luu.setZero();
}

}  // namespace ocp
