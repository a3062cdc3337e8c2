#pragma once
// The direct KKT solve of a shooting problem's local LQ model around a trajectory (x̄, ū): the oracle
// the DDP solvers are checked against (exact for LQ problems). Dense; for tests only.
#include <Eigen/LU>
#include <vector>

#include "ocp/ddp.hpp"

namespace testing_support {

struct KktSolution {
  std::vector<Eigen::VectorXd> xs, us;
};

inline KktSolution solveLqKkt(const Eigen::VectorXd& x0, const std::vector<const ocp::ActionModel*>& running,
                              const ocp::ActionModel& terminal, const std::vector<ocp::StateVector>& xbar,
                              const std::vector<ocp::ControlVector>& ubar) {
  const int N = static_cast<int>(running.size());
  std::vector<int> xOff(N + 1), uOff(N);
  int n = 0;
  for (int k = 1; k <= N; ++k) xOff[k] = n, n += (k < N ? running[k]->nx() : terminal.nx());
  for (int k = 0; k < N; ++k) uOff[k] = n, n += running[k]->nu();
  int m = 0;
  for (int k = 0; k < N; ++k) m += (k + 1 < N ? running[k + 1]->nx() : terminal.nx());
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n), A = Eigen::MatrixXd::Zero(m, n);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(n), b = Eigen::VectorXd::Zero(m);
  const Eigen::VectorXd dx0 = x0 - Eigen::VectorXd(xbar[0]);
  int row = 0;
  for (int k = 0; k <= N; ++k) {
    const ocp::ActionModel& model = k < N ? *running[k] : terminal;
    ocp::ActionData d;
    d.resize(model.nx(), model.nu());
    const ocp::ControlVector u = k < N ? ubar[k] : ocp::ControlVector::Zero(0);
    model.calc(d, xbar[k], u);
    model.calcDiff(d, xbar[k], u);
    const int nx = model.nx(), nu = model.nu();
    // cost: Lx dx + Lu du + ½ (dxᵀ Lxx dx + 2 duᵀ Lux dx + duᵀ Luu du); dx_0 is fixed
    if (k > 0) {
      g.segment(xOff[k], nx) += d.Lx;
      H.block(xOff[k], xOff[k], nx, nx) += d.Lxx;
    }
    if (k == N) break;
    g.segment(uOff[k], nu) += d.Lu;
    H.block(uOff[k], uOff[k], nu, nu) += d.Luu;
    if (k > 0) {
      H.block(uOff[k], xOff[k], nu, nx) += d.Lux;
      H.block(xOff[k], uOff[k], nx, nu) += d.Lux.transpose();
    } else {
      g.segment(uOff[k], nu) += d.Lux * dx0;
    }
    // dynamics: dx_{k+1} − Fx dx_k − Fu du_k = f(x̄_k, ū_k) − x̄_{k+1}
    const int nxn = static_cast<int>(d.next.size());
    A.block(row, xOff[k + 1], nxn, nxn).setIdentity();
    if (k > 0) A.block(row, xOff[k], nxn, nx) = -d.Fx;
    A.block(row, uOff[k], nxn, nu) = -d.Fu;
    b.segment(row, nxn) = d.next - xbar[k + 1];
    if (k == 0) b.segment(row, nxn) += d.Fx * dx0;
    row += nxn;
  }
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + m, n + m);
  K.topLeftCorner(n, n) = H;
  K.topRightCorner(n, m) = A.transpose();
  K.bottomLeftCorner(m, n) = A;
  Eigen::VectorXd rhs(n + m);
  rhs << -g, b;
  const Eigen::VectorXd z = K.fullPivLu().solve(rhs);
  KktSolution out;
  out.xs.push_back(x0);
  for (int k = 1; k <= N; ++k) out.xs.push_back(Eigen::VectorXd(xbar[k]) + z.segment(xOff[k], xbar[k].size()));
  for (int k = 0; k < N; ++k) out.us.push_back(Eigen::VectorXd(ubar[k]) + z.segment(uOff[k], running[k]->nu()));
  return out;
}

}  // namespace testing_support
