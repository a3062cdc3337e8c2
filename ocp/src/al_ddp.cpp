// The constrained DDP (ocp/ddp.hpp, AlDdpSettings): the augmented-Lagrangian outer loop of DdpMpc
// around our FDDP. The inner problem is the shooting problem of DdpMpc with the rows' terms ψ in place
// of the penalties (ocp/shooting.hpp); its multipliers live in DdpMpc::multipliers_.
#include <algorithm>
#include <cmath>
#include <limits>

#include "ocp/mpc.hpp"

namespace ocp {

namespace {

// One family's rows: their violation |max(g, −λ/ρ)| (feasibility and complementarity), and their
// multiplier updates.
struct Rows {
  double cap, rho, tolerance;
  bool update;
  double worst = 0.0;
  bool violated = false, belowCap = false;

  void operator()(double g, double& lambda) {
    worst = std::max(worst, std::abs(std::max(g, -lambda / rho)));
    const double next = std::clamp(lambda + rho * g, 0.0, cap);
    if (g > tolerance) {
      violated = true;
      belowCap = belowCap || next < cap;
    }
    if (update) lambda = next;
  }
};

}  // namespace

DdpMpc::Violation DdpMpc::violation(bool update) {
  const std::vector<StateVector>& xs = solver_.xs();
  const std::vector<ControlVector>& us = solver_.us();
  const double tol = al_.violationTolerance;
  Rows friction{al_.multiplierMax.friction, rho_.friction, tol, update};
  Rows kinematic{al_.multiplierMax.kinematic, rho_.kinematic, tol, update};
  Rows height{al_.multiplierMax.height, rho_.height, tol, update};
  std::array<Eigen::Matrix<double, 6, 1>, kFeet> gf;
  Eigen::Vector4d gk;
  for (int k = 0; k <= N_; ++k) {
    const NodeSpec& node = horizon_.nodes[k];
    NodeMultipliers& m = multipliers_[k];
    if (k < N_) {
      f_.frictionRows(node, us[runningPos_[k]], gf);
      for (int i = 0; i < kFeet; ++i) {
        if (!node.contacts[i]) continue;
        for (int row = 0; row < 6; ++row) friction(gf[i][row], m.friction[i][row]);
      }
    }
    if (!m.stateRows) continue;
    const StateVector& x = xs[runningPos_[k]];
    f_.kinematicRows(node, x, gk);
    for (int i = 0; i < kFeet; ++i) {
      if (node.contacts[i]) kinematic(gk[i], m.kinematic[i]);
    }
    if (f_.heightBounded()) height(f_.height(node, x), m.height);
  }
  auto family = [](const Rows& r) { return FamilyViolation{r.worst, r.violated, r.belowCap}; };
  return {family(friction), family(kinematic), family(height)};
}

DdpResult DdpMpc::solveConstrained(bool cold, std::chrono::steady_clock::time_point start) {
  using Clock = std::chrono::steady_clock;
  const bool wall = clock_ == SolveClock::Wall;
  const double deadline = cold ? al_.coldDeadline : al_.deadline;
  int budget = cold ? al_.coldMaxIterations : al_.maxIterations;
  if (!wall && deadline > 0.0) budget = std::min(budget, al_.timeModel.iterationsWithin(deadline));
  const Clock::time_point until =
      wall && deadline > 0.0 ? start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(deadline))
                             : Clock::time_point::max();
  solver_.setDeadline(until);
  // the penalties: ρ_init at a cold start; else the last update's, decayed by one growth factor in a
  // family whose ρ did not grow in the last update; the violations of the last outer iteration carried
  if (cold) {
    rho_ = al_.penaltyInit;
    const double inf = std::numeric_limits<double>::infinity();
    lastViolation_ = {inf, inf, inf};
  } else {
    if (!grew_.friction) rho_.friction = std::max(al_.penaltyInit.friction, rho_.friction / al_.penaltyGrowth);
    if (!grew_.kinematic) rho_.kinematic = std::max(al_.penaltyInit.kinematic, rho_.kinematic / al_.penaltyGrowth);
    if (!grew_.height) rho_.height = std::max(al_.penaltyInit.height, rho_.height / al_.penaltyGrowth);
  }
  grew_ = {};

  DdpSettings inner = settings_;  // the FDDP's line search and regularisation; its budget and tolerance below
  DdpResult result;
  int used = 0;
  double omega = al_.innerTolerance;
  auto finish = [&](DdpStatus status) {
    result.status = status;
    result.iterations = result.backwardPasses = used;
    solver_.setPassLimit(0);
    return result;
  };
  // The budget counts backward passes (with their derivatives and line search, regularisation retries
  // included): each inner solve gets what is left of it.
  for (int outer = 0;; ++outer) {
    inner.maxIterations = budget - used;
    inner.stopTolerance = std::max(al_.stationarityTolerance, omega);
    solver_.setPassLimit(budget - used);
    const DdpResult r = solver_.solve(inner);
    used += r.backwardPasses;
    result.cost = r.cost;
    result.stop = r.stop;
    result.gap = r.gap;
    result.feasible = r.feasible;
    const Violation v = violation(false);
    const double tol = al_.violationTolerance;
    result.violation = std::max({v.friction.worst, v.kinematic.worst, v.height.worst});
    if (r.status != DdpStatus::Converged && r.status != DdpStatus::MaxIterations) return finish(r.status);  // a failure
    const bool stationary = r.status == DdpStatus::Converged;
    const bool exact = stationary && r.stop <= al_.stationarityTolerance;
    if (exact && result.violation <= tol) return finish(DdpStatus::Converged);
    // a state family met, or its violated rows all at their caps
    auto settled = [&](const FamilyViolation& f) { return f.violated ? !f.belowCap : f.worst <= tol; };
    if (exact && (v.kinematic.violated || v.height.violated) && settled(v.kinematic) && settled(v.height) &&
        v.friction.worst <= tol) {
      // every violated kinematic and height row at its cap, the friction rows met: the ℓ1-penalised,
      // least-violating plan
      return finish(DdpStatus::LeastViolation);
    }
    if (!stationary) return finish(DdpStatus::MaxIterations);  // out of budget or time mid-solve
    // λ moves after a stationary inner solve (also when the budget is then spent: the next update starts from it)
    violation(true);
    ++result.outerIterations;
    omega *= 0.1;
    // a family whose violation stalls, with a violated row whose multiplier can still grow: a larger ρ
    auto grow = [&](const FamilyViolation& f, double last, double& rho, double max, bool& grew) {
      if (f.worst > tol && f.worst > al_.progress * last && f.belowCap && rho < max) {
        rho = std::min(max, rho * al_.penaltyGrowth);
        grew = true;
      }
    };
    grow(v.friction, lastViolation_.friction, rho_.friction, al_.penaltyMax.friction, grew_.friction);
    grow(v.kinematic, lastViolation_.kinematic, rho_.kinematic, al_.penaltyMax.kinematic, grew_.kinematic);
    grow(v.height, lastViolation_.height, rho_.height, al_.penaltyMax.height, grew_.height);
    lastViolation_ = {v.friction.worst, v.kinematic.worst, v.height.worst};
    if (used >= budget || (until != Clock::time_point::max() && Clock::now() > until)) {
      return finish(DdpStatus::MaxIterations);
    }
  }
}

}  // namespace ocp
