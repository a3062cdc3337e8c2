#include "ocp/ddp.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace ocp {

void ActionData::resize(int nx, int nu) {
  next.resize(nx);
  Fx.resize(nx, nx);
  Fu.resize(nx, nu);
  Lx.resize(nx);
  Lu.resize(nu);
  Lxx.resize(nx, nx);
  Lux.resize(nu, nx);
  Luu.resize(nu, nu);
}

const char* toString(DdpStatus s) {
  switch (s) {
    case DdpStatus::Converged: return "converged";
    case DdpStatus::MaxIterations: return "max-iterations";
    case DdpStatus::LineSearchFailed: return "line-search-failed";
    case DdpStatus::RegularizationFailed: return "regularization-failed";
    case DdpStatus::NotFinite: return "not-finite";
  }
  return "?";
}

FddpSolver::FddpSolver(int capacity)
    : capacity_(capacity),
      data_(capacity + 1),
      dataTry_(capacity + 1),
      xs_(capacity + 1),
      xsTry_(capacity + 1),
      gaps_(capacity + 1),
      Vx_(capacity + 1),
      us_(capacity),
      usTry_(capacity),
      k_(capacity),
      Qu_(capacity),
      Vxx_(capacity + 1),
      K_(capacity),
      Quu_(capacity),
      llt_(kMaxControl) {
  running_.reserve(capacity);
}

void FddpSolver::setProblem(const Eigen::Ref<const StateVector>& x0, const std::vector<const ActionModel*>& running,
                            const ActionModel& terminal) {
  if (static_cast<int>(running.size()) > capacity_) {
    throw std::invalid_argument("FddpSolver: " + std::to_string(running.size()) + " nodes exceed the capacity of " +
                                std::to_string(capacity_));
  }
  running_.assign(running.begin(), running.end());
  terminal_ = &terminal;
  x0_ = x0;
  const int N = nodes();
  for (int k = 0; k <= N; ++k) {
    const int nx = k < N ? running_[k]->nx() : terminal.nx();
    const int nu = k < N ? running_[k]->nu() : 0;
    if (k < N && k + 1 <= N) {
      const int nxNext = k + 1 < N ? running_[k + 1]->nx() : terminal.nx();
      if (nxNext != nx) throw std::invalid_argument("FddpSolver: state dimension changes at node " + std::to_string(k));
    }
    data_[k].resize(nx, nu);
    dataTry_[k].resize(nx, nu);
    if (xs_[k].size() != nx) xs_[k] = StateVector::Zero(nx);
    xsTry_[k].resize(nx);
    gaps_[k].resize(nx);
    Vx_[k].resize(nx);
    Vxx_[k].resize(nx, nx);
    if (k < N) {
      if (us_[k].size() != nu) us_[k] = ControlVector::Zero(nu);
      usTry_[k].resize(nu);
      k_[k].resize(nu);
      Qu_[k].resize(nu);
      K_[k].resize(nu, nx);
      Quu_[k].resize(nu, nu);
    }
  }
}

double FddpSolver::rollout() {
  const int N = nodes();
  double cost = 0.0;
  gaps_[0] = x0_ - xs_[0];
  for (int k = 0; k < N; ++k) {
    running_[k]->calc(data_[k], xs_[k], us_[k]);
    cost += data_[k].cost;
    gaps_[k + 1] = data_[k].next - xs_[k + 1];
  }
  terminal_->calc(data_[N], xs_[N], us_[0].head(0));
  return cost + data_[N].cost;
}

void FddpSolver::derivatives() {
  const int N = nodes();
  for (int k = 0; k < N; ++k) running_[k]->calcDiff(data_[k], xs_[k], us_[k]);
  terminal_->calcDiff(data_[N], xs_[N], us_[0].head(0));
}

bool FddpSolver::backwardPass(double& stop, double& d1, double& d2) {
  const int N = nodes();
  Vx_[N] = data_[N].Lx;
  Vxx_[N] = data_[N].Lxx;
  stop = d1 = d2 = 0.0;
  StateVector Vx, Qx;
  MatrixXX VxxFx, Qxx;
  MatrixUX Qux;
  MatrixXU VxxFu;
  for (int k = N - 1; k >= 0; --k) {
    const ActionData& d = data_[k];
    const int nu = static_cast<int>(d.Lu.size());
    // the value function at the next node, expanded around the end of this node's rollout (the gap)
    Vx.noalias() = Vx_[k + 1] + Vxx_[k + 1] * gaps_[k + 1];
    Qx = d.Lx;
    Qx.noalias() += d.Fx.transpose() * Vx;
    VxxFx.noalias() = Vxx_[k + 1] * d.Fx;
    Qxx = d.Lxx;
    Qxx.noalias() += d.Fx.transpose() * VxxFx;
    if (nu == 0) {
      Vx_[k] = Qx;
      Vxx_[k] = 0.5 * (Qxx + Qxx.transpose());
      continue;
    }
    ControlVector& Qu = Qu_[k];
    Qu = d.Lu;
    Qu.noalias() += d.Fu.transpose() * Vx;
    VxxFu.noalias() = Vxx_[k + 1] * d.Fu;
    MatrixUU& Quu = Quu_[k];
    Quu = d.Luu;
    Quu.noalias() += d.Fu.transpose() * VxxFu;
    Quu.diagonal().array() += reg_;
    Qux = d.Lux;
    Qux.noalias() += d.Fu.transpose() * VxxFx;
    llt_.compute(Quu);
    if (llt_.info() != Eigen::Success) return false;
    k_[k] = -Qu;
    llt_.solveInPlace(k_[k]);
    K_[k] = -Qux;
    llt_.solveInPlace(K_[k]);
    Vx_[k] = Qx;
    Vx_[k].noalias() += Qux.transpose() * k_[k];
    Vxx_[k] = Qxx;
    Vxx_[k].noalias() += Qux.transpose() * K_[k];
    Vxx_[k] = 0.5 * (Vxx_[k] + Vxx_[k].transpose()).eval();
    stop += Qu.squaredNorm();
    d1 += Qu.dot(k_[k]);
    d2 += k_[k].dot(Quu * k_[k]);
  }
  return std::isfinite(stop);
}

double FddpSolver::forwardPass(double alpha) {
  const int N = nodes();
  double cost = 0.0;
  xsTry_[0] = xs_[0] + alpha * gaps_[0];
  for (int k = 0; k < N; ++k) {
    usTry_[k] = us_[k] + alpha * k_[k];
    usTry_[k].noalias() += K_[k] * (xsTry_[k] - xs_[k]);
    running_[k]->calc(dataTry_[k], xsTry_[k], usTry_[k]);
    cost += dataTry_[k].cost;
    xsTry_[k + 1] = dataTry_[k].next - (1.0 - alpha) * gaps_[k + 1];
    if (!std::isfinite(cost)) return std::numeric_limits<double>::infinity();
  }
  terminal_->calc(dataTry_[N], xsTry_[N], usTry_[0].head(0));
  cost += dataTry_[N].cost;
  return std::isfinite(cost) ? cost : std::numeric_limits<double>::infinity();
}

DdpResult FddpSolver::solve(const DdpSettings& s) {
  const int N = nodes();
  if (!terminal_) throw std::logic_error("FddpSolver::solve: setProblem first");
  DdpResult result;
  auto decrease = [&] { reg_ = reg_ / s.regularizationFactor < s.regularizationMin ? 0.0 : reg_ / s.regularizationFactor; };
  auto increase = [&] { reg_ = std::max(s.regularizationMin, reg_ * s.regularizationFactor); };
  decrease();
  auto maxGap = [&] {
    double g = 0.0;
    for (int k = 0; k <= N; ++k) g = std::max(g, gaps_[k].cwiseAbs().maxCoeff());
    return g;
  };
  double cost = rollout();
  if (!std::isfinite(cost)) {
    result.status = DdpStatus::NotFinite;
    return result;
  }
  for (int iter = 0;; ++iter) {
    derivatives();
    double stop = 0.0, d1 = 0.0, d2 = 0.0;
    while (!backwardPass(stop, d1, d2)) {
      increase();
      if (reg_ > s.regularizationMax) {
        result.status = DdpStatus::RegularizationFailed;
        result.cost = cost;
        result.gap = maxGap();
        return result;
      }
    }
    const double gap = maxGap();
    const bool feasible = gap <= s.gapTolerance;
    result.stop = stop;
    result.cost = cost;
    result.gap = gap;
    if (feasible && stop < s.stopTolerance) {
      result.status = DdpStatus::Converged;
      return result;
    }
    if (iter >= s.maxIterations) {
      result.status = DdpStatus::MaxIterations;
      return result;
    }
    bool accepted = false;
    for (double alpha = 1.0; alpha >= s.minStep; alpha *= 0.5) {
      const double trial = forwardPass(alpha);
      if (!std::isfinite(trial)) continue;
      // From an infeasible iterate the step closes a fraction alpha of every gap: accept the first finite
      // one (the cost of an infeasible trajectory is no yardstick). From a feasible one: Armijo.
      const double expected = -alpha * (d1 + 0.5 * alpha * d2);
      if (!feasible || cost - trial >= s.acceptStep * expected || (expected < 1e-14 && trial <= cost)) {
        std::swap(xs_, xsTry_);
        std::swap(us_, usTry_);
        std::swap(data_, dataTry_);  // the trial rollout is the new iterate's calc
        cost = trial;
        accepted = true;
        if (alpha == 1.0) decrease();
        break;
      }
    }
    if (!accepted) {
      increase();
      if (reg_ > s.regularizationMax) {
        result.status = DdpStatus::LineSearchFailed;
        return result;
      }
      continue;
    }
    ++result.iterations;
    gaps_[0] = x0_ - xs_[0];
    for (int k = 0; k < N; ++k) gaps_[k + 1] = data_[k].next - xs_[k + 1];
  }
}

}  // namespace ocp
