#include "ocp/shooting.hpp"

namespace ocp {

namespace {

// The constraint rows' terms: the paper's penalties, or the augmented-Lagrangian terms when multipliers are set.
double frictionTerm(const CentroidalFormulation& f, const NodeSpec& node, const Eigen::Ref<const ControlVector>& u,
                    const NodeMultipliers* m, const AlPenalty* rho, const AlPenalty* cap, ControlVector* gu,
                    MatrixUU* Huu) {
  return m ? f.frictionAugmented(node, u, *m, rho->friction, cap->friction, gu, Huu) : f.frictionPenalty(node, u, gu, Huu);
}

double kinematicTerm(const CentroidalFormulation& f, const NodeSpec& node, const Eigen::Ref<const StateVector>& x,
                     const NodeMultipliers* m, const AlPenalty* rho, const AlPenalty* cap, StateVector* gx,
                     MatrixXX* Hxx) {
  return m ? f.kinematicAugmented(node, x, *m, rho->kinematic, cap->kinematic, gx, Hxx) : f.kinematicPenalty(node, x, gx, Hxx);
}

double heightTerm(const CentroidalFormulation& f, const NodeSpec& node, const Eigen::Ref<const StateVector>& x,
                  const NodeMultipliers* m, const AlPenalty* rho, const AlPenalty* cap, StateVector* gx, MatrixXX* Hxx) {
  return m ? f.heightAugmented(node, x, *m, rho->height, cap->height, gx, Hxx) : f.heightPenalty(node, x, gx, Hxx);
}

}  // namespace

void CentroidalRunningModel::calc(ActionData& d, const Eigen::Ref<const StateVector>& x,
                                  const Eigen::Ref<const ControlVector>& u) const {
  f_.dynamics(node_, x, u, d.next);
  d.cost = f_.trackingCost(node_, x, nullptr, nullptr) + f_.forceCost(node_, u, nullptr, nullptr) +
           f_.footholdCost(node_, x, nullptr, nullptr) + frictionTerm(f_, node_, u, multipliers_, rho_, cap_, nullptr, nullptr) +
           kinematicTerm(f_, node_, x, multipliers_, rho_, cap_, nullptr, nullptr) +
           heightTerm(f_, node_, x, multipliers_, rho_, cap_, nullptr, nullptr);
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
  frictionTerm(f_, node_, u, multipliers_, rho_, cap_, &d.Lu, &d.Luu);
  kinematicTerm(f_, node_, x, multipliers_, rho_, cap_, &d.Lx, &d.Lxx);
  heightTerm(f_, node_, x, multipliers_, rho_, cap_, &d.Lx, &d.Lxx);
}

void CentroidalTerminalModel::calc(ActionData& d, const Eigen::Ref<const StateVector>& x,
                                   const Eigen::Ref<const ControlVector>&) const {
  d.next = x;
  d.cost = f_.trackingCost(node_, x, nullptr, nullptr) + f_.footholdCost(node_, x, nullptr, nullptr) +
           kinematicTerm(f_, node_, x, multipliers_, rho_, cap_, nullptr, nullptr) +
           heightTerm(f_, node_, x, multipliers_, rho_, cap_, nullptr, nullptr);
}

void CentroidalTerminalModel::calcDiff(ActionData& d, const Eigen::Ref<const StateVector>& x,
                                       const Eigen::Ref<const ControlVector>&) const {
  d.Lx.setZero();
  d.Lxx.setZero();
  f_.trackingCost(node_, x, &d.Lx, &d.Lxx);
  f_.footholdCost(node_, x, &d.Lx, &d.Lxx);
  kinematicTerm(f_, node_, x, multipliers_, rho_, cap_, &d.Lx, &d.Lxx);
  heightTerm(f_, node_, x, multipliers_, rho_, cap_, &d.Lx, &d.Lxx);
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
