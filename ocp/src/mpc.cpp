#include "ocp/mpc.hpp"

#include <chrono>

namespace ocp {

void planHorizon(const CentroidalFormulation& f, const MpcInput& input, const GaitSchedule& gait, Horizon& h) {
  const OcpConfig& c = f.config();
  const int N = c.horizon;
  planReference(input.x0.head<3>(), input.x0[5], input.reference, input.height, c.dt, N, h.xref);
  // eq. 11's h: measured (the CoM height of x0) as printed, the reference in the authors' code
  const double height = c.heuristic == Heuristic::Paper ? input.x0[2] : input.height;
  planFootholds(c, f.robot(), gait, h.xref, input.feet, input.velocity, input.reference, height, h.footholds);
  completeHorizon(f, gait, h);
}

void completeHorizon(const CentroidalFormulation& f, const GaitSchedule& gait, Horizon& h) {
  const int N = static_cast<int>(h.xref.size()) - 1;
  h.nodes.resize(N + 1);
  h.touchdown.resize(N + 1);
  for (int k = 0; k <= N; ++k) {
    const Contacts now = gait.at(k);
    h.nodes[k] = f.makeNode(now, h.footholds[k], h.xref[k]);
    Contacts td{};
    if (k > 0) {
      const Contacts before = gait.at(k - 1);
      for (int i = 0; i < kFeet; ++i) td[i] = now[i] && !before[i];
    }
    h.touchdown[k] = td;
  }
}

DdpMpc::DdpMpc(const CentroidalFormulation& formulation, const DdpSettings& settings)
    : f_(formulation),
      settings_(settings),
      N_(formulation.config().horizon),
      running_(N_, CentroidalRunningModel(formulation)),
      steps_(N_ + 1, StepModel(formulation)),
      terminal_(formulation),
      runningPos_(N_ + 1, 0),
      stepPos_(N_ + 1, -1),
      solver_(2 * N_ + 1),
      prevX_(N_ + 1),
      prevPreStepX_(N_ + 1),
      prevU_(N_),
      prevStepU_(N_ + 1),
      prevStep_(N_ + 1, false) {
  sequence_.reserve(2 * N_ + 1);
  solution_.contacts.resize(N_ + 1);
  solution_.footholds.resize(N_ + 1);
  solution_.forceTrajectory.resize(N_);
  solution_.states.resize(N_ + 1);
}

DdpMpc::DdpMpc(const CentroidalFormulation& formulation, const DdpSettings& settings, const AlDdpSettings& constrained,
               SolveClock clock)
    : DdpMpc(formulation, settings) {
  robot::config::validate(settings_);
  al_ = constrained;
  robot::config::validate(al_);  // (the nested penalties, caps and time model too)
  constrained_ = true;
  clock_ = clock;
  multipliers_.resize(N_ + 1);
  prevMultipliers_.resize(N_ + 1);
  for (NodeMultipliers& m : multipliers_) m.setZero();  // (guess() sets them each update)
  prevK_.resize(N_ + 1);
  prevStepK_.resize(N_ + 1);
  prevContacts_.resize(N_ + 1);
  prevTouchdown_.resize(N_ + 1);
  gains_.resize(2 * N_ + 1);
  guessXs_.resize(2 * N_ + 2), guessUs_.resize(2 * N_ + 1);  // the sequence's capacity (bounded vectors: no heap)
  rho_ = al_.penaltyInit;
  for (int k = 0; k < N_; ++k) running_[k].setMultipliers(&multipliers_[k], &rho_, &al_.multiplierMax);
  terminal_.setMultipliers(&multipliers_[N_], &rho_, &al_.multiplierMax);
}

void DdpMpc::build(const MpcInput& input, const GaitSchedule& gait) {
  planHorizon(f_, input, gait, horizon_);
  const bool footsteps = f_.variant() == Variant::Footsteps;
  sequence_.clear();
  for (int k = 0; k <= N_; ++k) {
    const bool step = footsteps && stanceCount(horizon_.touchdown[k]) > 0;
    stepPos_[k] = -1;
    if (step) {
      steps_[k].setStep({horizon_.touchdown[k]});
      stepPos_[k] = static_cast<int>(sequence_.size());
      sequence_.push_back(&steps_[k]);
    }
    runningPos_[k] = static_cast<int>(sequence_.size());
    if (k < N_) {
      running_[k].setNode(horizon_.nodes[k]);
      sequence_.push_back(&running_[k]);
    } else {
      terminal_.setNode(horizon_.nodes[k]);
    }
  }
  // x0, with the footholds of the footstep variant: stance feet where they stand, the others at the
  // heuristic's next foothold (moved by their step node anyway).
  x0_.resize(f_.nx());
  x0_.head<12>() = input.x0;
  if (footsteps) {
    for (int i = 0; i < kFeet; ++i) {
      const Vector3 r = gait.at(0)[i] ? input.feet[i] : horizon_.footholds[0][i];
      x0_.segment<2>(12 + 2 * i) = r.head<2>();
    }
  }
  solver_.setProblem(x0_, sequence_, terminal_);
}

double yawUnwrapOffset(double yaw, double previousYaw) {
  const double twoPi = 2.0 * M_PI;
  return twoPi * std::round((yaw - previousYaw) / twoPi);
}

void DdpMpc::guess() {
  std::vector<StateVector>& xs = solver_.xs();
  std::vector<ControlVector>& us = solver_.us();
  // the previous plan on the branch of x0's yaw (a heading that crossed ±π since then)
  const double yawOffset = hasPrevious_ ? yawUnwrapOffset(x0_[5], prevX_[1][5]) : 0.0;
  const double m = f_.robot().mass, g = f_.robot().gravity;
  auto defaultControl = [&](int k) {
    const int nc = stanceCount(running_[k].node().contacts);
    ControlVector u = ControlVector::Zero(3 * nc);
    for (int j = 0; j < nc; ++j) u[3 * j + 2] = m * g / nc;
    return u;
  };
  for (int k = 0; k <= N_; ++k) {
    // running node k now is node k + 1 of the previous update; a cold start follows the reference
    const bool shifted = hasPrevious_ && k + 1 <= N_;
    StateVector x = x0_;
    if (shifted) {
      x = prevX_[k + 1];
    } else if (hasPrevious_) {
      x = prevX_[N_];
    } else {
      x.head<12>() = horizon_.xref[k];
    }
    if (hasPrevious_) x[5] += yawOffset;
    xs[runningPos_[k]] = x;
    if (stepPos_[k] >= 0) {
      const bool prevHad = shifted && prevStep_[k + 1];
      xs[stepPos_[k]] = prevHad ? prevPreStepX_[k + 1] : x;
      if (prevHad) xs[stepPos_[k]][5] += yawOffset;
      us[stepPos_[k]] = prevHad ? prevStepU_[k + 1] : ControlVector::Zero(steps_[k].nu());
    }
    if (k < N_) {
      const bool sameShape = shifted && k + 1 < N_ && prevU_[k + 1].size() == running_[k].nu();
      us[runningPos_[k]] = sameShape ? prevU_[k + 1] : defaultControl(k);
    }
    if (constrained_) {  // the gains and multipliers by time, like the states, where the node's feet are the same
      const bool sameFeet = shifted && k + 1 < N_ && prevContacts_[k + 1] == horizon_.nodes[k].contacts;
      if (k < N_) gains_[runningPos_[k]] = sameFeet ? prevK_[k + 1] : MatrixUX(0, 0);
      const bool sameStep = shifted && prevStep_[k + 1] && prevTouchdown_[k + 1] == horizon_.touchdown[k];
      if (stepPos_[k] >= 0) gains_[stepPos_[k]] = sameStep ? prevStepK_[k + 1] : MatrixUX(0, 0);
      NodeMultipliers& lambda = multipliers_[k];
      if (hasPrevious_) {
        lambda = prevMultipliers_[std::min(k + 1, N_)];
      } else {
        lambda.setZero();
      }
      lambda.stateRows = k > 0;  // node 0's state is x0: its rows are constants
      for (int i = 0; i < kFeet; ++i) {
        if (horizon_.nodes[k].contacts[i]) continue;
        lambda.friction[i].setZero();
        lambda.kinematic[i] = 0.0;
      }
    }
  }
}

void DdpMpc::store() {
  const std::vector<StateVector>& xs = solver_.xs();
  const std::vector<ControlVector>& us = solver_.us();
  for (int k = 0; k <= N_; ++k) {
    prevX_[k] = xs[runningPos_[k]];
    prevStep_[k] = stepPos_[k] >= 0;
    if (prevStep_[k]) {
      prevPreStepX_[k] = xs[stepPos_[k]];
      prevStepU_[k] = us[stepPos_[k]];
    }
    if (k < N_) prevU_[k] = us[runningPos_[k]];
  }
  if (constrained_) {
    prevMultipliers_ = multipliers_;  // (equal sizes: no allocation)
    for (int k = 0; k <= N_; ++k) {
      prevContacts_[k] = horizon_.nodes[k].contacts;
      prevTouchdown_[k] = horizon_.touchdown[k];
      if (k < N_) prevK_[k] = solver_.gains()[runningPos_[k]];
      if (stepPos_[k] >= 0) prevStepK_[k] = solver_.gains()[stepPos_[k]];
    }
  }
  hasPrevious_ = true;
}

// The shifted guess rolled out from x0 through the shifted feedback gains: a feasible start, so that the
// line search is Armijo's from the first step. Far from where they were linearised the gains can drive
// the rollout away (seen turning at 5 rad/s: states off by metres within the horizon). A warm rollout
// that strays from the guess by more than kRolloutDrift beyond where it started (x0 against the guess's
// first state: a push moves x0) is not used: the guess is kept with its gaps, as the penalty DDP starts,
// and FDDP closes them.
void DdpMpc::closeGaps(bool cold) {
  std::vector<StateVector>& xs = solver_.xs();
  std::vector<ControlVector>& us = solver_.us();
  for (std::size_t k = 0; k < xs.size(); ++k) guessXs_[k] = xs[k];
  for (std::size_t k = 0; k < us.size(); ++k) guessUs_[k] = us[k];
  solver_.closeGaps(gains_);
  if (cold) return;
  const double start = (x0_ - guessXs_[0]).cwiseAbs().maxCoeff();
  bool strayed = false;
  for (std::size_t k = 1; k < xs.size() && !strayed; ++k) {
    if (xs[k].size() == 0 || xs[k].size() != guessXs_[k].size()) continue;
    const double d = (xs[k] - guessXs_[k]).cwiseAbs().maxCoeff();
    strayed = !(d <= start + kRolloutDrift);  // (a non-finite rollout strays too)
  }
  if (strayed) {
    for (std::size_t k = 0; k < xs.size(); ++k) xs[k] = guessXs_[k];
    for (std::size_t k = 0; k < us.size(); ++k) us[k] = guessUs_[k];
  }
}

const MpcSolution& DdpMpc::update(const MpcInput& input, const GaitSchedule& gait) {
  const auto start = std::chrono::steady_clock::now();
  build(input, gait);
  const bool cold = !hasPrevious_;
  solution_.start = cold ? "cold" : "warm";  // (guess(): the previous solution shifted, if any)
  guess();
  if (constrained_) closeGaps(cold);
  result_ = constrained_ ? solveConstrained(cold, start) : solver_.solve(settings_);
  if (constrained_ && !(result_.violation <= kDivergedViolation) && result_.status != DdpStatus::NotFinite) {
    result_.status = DdpStatus::Diverged;
  }
  store();
  // a constrained solve that met a non-finite value or diverged keeps nothing of it: the next update starts cold
  if (constrained_ && (result_.status == DdpStatus::NotFinite || result_.status == DdpStatus::Diverged)) hasPrevious_ = false;
  solution_.solveSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  solution_.modelSeconds = (constrained_ ? al_.timeModel : settings_.timeModel).seconds(result_.iterations);

  MpcSolution& s = solution_;
  s.ok = result_.ok();
  s.status = toString(result_.status);
  s.iterations = result_.iterations;
  s.cost = result_.cost;
  s.reference = horizon_.xref;
  const std::vector<StateVector>& xs = solver_.xs();
  const std::vector<ControlVector>& us = solver_.us();
  for (int k = 0; k <= N_; ++k) {
    const StateVector& x = xs[runningPos_[k]];
    s.states[k] = x.head<12>();
    for (int i = 0; i < kFeet; ++i) {
      s.footholds[k][i] = f_.variant() == Variant::Footsteps ? f_.foothold(running_[0].node(), i, x) : horizon_.footholds[k][i];
    }
    s.contacts[k] = horizon_.nodes[k].contacts;
    if (k == N_) break;
    const NodeSpec& node = running_[k].node();
    const ControlVector& u = us[runningPos_[k]];
    for (int i = 0, j = 0; i < kFeet; ++i) {
      s.forceTrajectory[k][i] = node.contacts[i] ? Vector3(u.segment<3>(3 * j++)) : Vector3::Zero();
    }
  }
  s.forces = s.forceTrajectory[0];
  return s;
}

double frictionViolation(const CentroidalFormulation& f, const MpcSolution& s) {
  double worst = 0.0;
  for (std::size_t k = 0; k < s.forceTrajectory.size(); ++k) {
    for (int i = 0; i < kFeet; ++i) {
      if (!s.contacts[k][i]) continue;
      const auto g = f.frictionMatrix() * s.forceTrajectory[k][i] - f.frictionBound();
      worst = std::max(worst, g.maxCoeff());
    }
  }
  return worst;
}

double kinematicViolation(const CentroidalFormulation& f, const MpcSolution& s) {
  double worst = 0.0;
  for (std::size_t k = 1; k < s.states.size(); ++k) {
    const Contacts& c = s.contacts[k];
    StateVector x(f.nx());
    x.head<12>() = s.states[k];
    NodeSpec node = f.makeNode(c, s.footholds[k], s.reference[k]);
    if (f.nx() == 20) {
      for (int i = 0; i < kFeet; ++i) x.segment<2>(12 + 2 * i) = s.footholds[k][i].head<2>();
    }
    for (int i = 0; i < kFeet; ++i) {
      if (c[i]) worst = std::max(worst, f.kinematic(node, i, x, 1.0, nullptr, nullptr));
    }
  }
  return worst;
}

double heightViolation(const CentroidalFormulation& f, const MpcSolution& s) {
  double worst = 0.0;
  if (!f.heightBounded()) return worst;
  for (std::size_t k = 1; k < s.states.size(); ++k) {
    NodeSpec node;  // (the bound reads the reference height only)
    node.xref = s.reference[k];
    StateVector x = StateVector::Zero(f.nx());
    x.head<12>() = s.states[k];
    worst = std::max(worst, f.height(node, x));
  }
  return worst;
}

}  // namespace ocp
