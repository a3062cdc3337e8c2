#include "wbc/qp.hpp"

#include <cmath>
#include <limits>

namespace wbc {

const char* toString(QpStatus s) {
  switch (s) {
    case QpStatus::Optimal: return "optimal";
    case QpStatus::Infeasible: return "infeasible";
    case QpStatus::NotConvex: return "not-convex";
    case QpStatus::MaxIterations: return "max-iterations";
    case QpStatus::InvalidInput: return "invalid-input";
  }
  return "?";
}

void QpSolver::step(const QpVector& n, QpVector& z, QpBounds& r) {
  const int q = static_cast<int>(N_.cols());
  Gn_.noalias() = Ginv_ * n;
  if (q == 0) {
    z = Gn_;
    r.resize(0);
    return;
  }
  // r = (Nᵀ G⁻¹ N)⁻¹ Nᵀ G⁻¹ n,  z = G⁻¹ (n − N r)
  r.noalias() = GN_.transpose() * n;
  r = M_.ldlt().solve(r);
  z = Gn_;
  z.noalias() -= GN_ * r;
}

void QpSolver::drop(int k) {
  const int q = static_cast<int>(N_.cols());
  for (int j = k; j + 1 < q; ++j) {
    N_.col(j) = N_.col(j + 1);
    GN_.col(j) = GN_.col(j + 1);
    M_.col(j) = M_.col(j + 1);
    u_[j] = u_[j + 1];
    active_[j] = active_[j + 1];
    sign_[j] = sign_[j + 1];
  }
  for (int j = k; j + 1 < q; ++j) M_.row(j) = M_.row(j + 1);
  N_.conservativeResize(Eigen::NoChange, q - 1);
  GN_.conservativeResize(Eigen::NoChange, q - 1);
  M_.conservativeResize(q - 1, q - 1);
  u_.conservativeResize(q - 1);
  active_.conservativeResize(q - 1);
  sign_.conservativeResize(q - 1);
}

QpStatus QpSolver::solve(const QpMatrix& G, const QpVector& g, const QpConstraints& E, const QpBounds& e,
                         const QpConstraints& C, const QpBounds& c) {
  const int n = static_cast<int>(G.rows()), me = static_cast<int>(E.cols()), mi = static_cast<int>(C.cols());
  iterations_ = 0;
  lambda_.setZero(me);
  mu_.setZero(mi);
  x_.setZero(n);
  if (!G.allFinite() || !g.allFinite() || !E.allFinite() || !e.allFinite() || !C.allFinite() || !c.allFinite()) {
    return QpStatus::InvalidInput;
  }
  lltG_.compute(G);
  if (lltG_.info() != Eigen::Success) return QpStatus::NotConvex;
  Ginv_.setIdentity(n, n);
  lltG_.solveInPlace(Ginv_);
  x_ = -(Ginv_ * g);
  N_.resize(n, 0);
  GN_.resize(n, 0);
  M_.resize(0, 0);
  u_.resize(0);
  active_.resize(0);
  sign_.resize(0);
  const int maxIterations = 10 * (n + me + mi) + 10;

  // Adds constraint `id` (normal nrm, bound b: nrmᵀx ≥ b, or = b for an equality) to the active set.
  QpVector z(n), nrm(n);
  QpBounds r;
  auto add = [&](int id, QpVector normal, double b, bool equality) -> QpStatus {
    double s = normal.dot(x_) - b;
    double sign = 1.0;
    if (equality && s > 0.0) normal = -normal, b = -b, s = -s, sign = -1.0;  // approach it from below
    double up = 0.0;  // the multiplier of the constraint being added
    const double scale = 1.0 + normal.norm() * (1.0 + x_.norm()) + std::abs(b);
    while (true) {
      if (++iterations_ > maxIterations) return QpStatus::MaxIterations;
      step(normal, z, r);
      // the largest dual step keeping the active inequalities' multipliers nonnegative
      double t1 = std::numeric_limits<double>::infinity();
      int k = -1;
      for (int j = 0; j < r.size(); ++j) {
        if (active_[j] < 0 && r[j] > 0.0 && u_[j] / r[j] < t1) t1 = u_[j] / r[j], k = j;
      }
      const double zn = z.dot(normal);
      if (z.norm() <= 1e-12 * (1.0 + normal.norm())) {  // the normal depends on the active ones
        if (k < 0) return std::abs(s) <= tolerance * scale ? QpStatus::Optimal : QpStatus::Infeasible;
        u_.head(r.size()) -= t1 * r;
        up += t1;
        drop(k);
        continue;
      }
      const double t2 = -s / zn;
      const double t = std::min(t1, t2);
      x_ += t * z;
      u_.head(r.size()) -= t * r;
      up += t;
      s = normal.dot(x_) - b;
      if (t2 <= t1) {  // full step: the constraint joins the active set
        const int q = static_cast<int>(N_.cols());
        if (q >= n) return QpStatus::Infeasible;  // more than n independent normals: round-off has lost the set
        N_.conservativeResize(Eigen::NoChange, q + 1);
        N_.col(q) = normal;
        GN_.conservativeResize(Eigen::NoChange, q + 1);
        GN_.col(q) = Gn_;  // G⁻¹ normal, from the last step
        M_.conservativeResize(q + 1, q + 1);
        M_.col(q).head(q + 1) = N_.transpose() * Gn_;
        M_.row(q).head(q) = M_.col(q).head(q).transpose();
        u_.conservativeResize(q + 1);
        u_[q] = up;
        active_.conservativeResize(q + 1);
        active_[q] = id;
        sign_.conservativeResize(q + 1);
        sign_[q] = sign;
        return QpStatus::Optimal;
      }
      drop(k);  // partial step: an inequality leaves, try again
    }
  };

  for (int i = 0; i < me; ++i) {
    nrm = E.col(i);
    const QpStatus st = add(i, nrm, e[i], true);
    if (st != QpStatus::Optimal) return st;
  }
  while (true) {
    // the most violated inactive inequality
    int worst = -1;
    double violation = 0.0;
    for (int i = 0; i < mi; ++i) {
      bool isActive = false;
      for (int j = 0; j < active_.size(); ++j) isActive |= active_[j] == -1 - i;
      if (isActive) continue;
      const double s = C.col(i).dot(x_) - c[i];
      const double scale = 1.0 + C.col(i).norm() * (1.0 + x_.norm()) + std::abs(c[i]);
      if (s < -tolerance * scale && s < violation) violation = s, worst = i;
    }
    if (worst < 0) break;
    nrm = C.col(worst);
    const QpStatus st = add(-1 - worst, nrm, c[worst], false);
    if (st != QpStatus::Optimal) return st;
  }
  for (int j = 0; j < active_.size(); ++j) {
    if (active_[j] >= 0) {
      lambda_[active_[j]] = sign_[j] * u_[j];
    } else {
      mu_[-1 - active_[j]] = u_[j];
    }
  }
  return QpStatus::Optimal;
}

}  // namespace wbc
