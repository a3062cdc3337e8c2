#pragma once
// Sparse symmetric test matrices as triplets, and their inertia from a dense eigen-decomposition: the
// references of the sparse LDLT's tests (its own API and Ipopt's MA27 entry points).
#include <Eigen/Dense>

#include <random>
#include <utility>
#include <vector>

namespace solo::test {

/// A symmetric matrix as triplets (0-based, either triangle, duplicates summed).
struct Triplets {
  int n = 0;
  std::vector<int> rows, cols;
  std::vector<double> values;
  void add(int i, int j, double v) { rows.push_back(i), cols.push_back(j), values.push_back(v); }
  Eigen::MatrixXd dense() const {
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
    for (size_t t = 0; t < rows.size(); ++t) {
      a(rows[t], cols[t]) += values[t];
      if (rows[t] != cols[t]) a(cols[t], rows[t]) += values[t];
    }
    return a;
  }
};

struct Inertia {
  int positive = 0, negative = 0, zero = 0;
};

/// The signs of the eigenvalues, those below relTol of the largest in magnitude counted as zero.
inline Inertia eigenInertia(const Eigen::MatrixXd& a, double relTol = 1e-10) {
  const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(a).eigenvalues();
  const double tol = relTol * ev.cwiseAbs().maxCoeff();
  Inertia in;
  for (int i = 0; i < ev.size(); ++i) (ev[i] > tol ? in.positive : ev[i] < -tol ? in.negative : in.zero) += 1;
  return in;
}

/// Entries uniform in (−1, 1): each diagonal present with probability 1 − zeroDiagonalShare, each pair
/// (i, j) with probability `density`, in either triangle.
inline Triplets randomSymmetric(int n, double density, double zeroDiagonalShare, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0), coin(0.0, 1.0);
  Triplets t;
  t.n = n;
  for (int i = 0; i < n; ++i) {
    if (coin(rng) >= zeroDiagonalShare) t.add(i, i, uniform(rng));
    for (int j = 0; j < i; ++j) {
      if (coin(rng) < density) (coin(rng) < 0.5 ? t.add(i, j, uniform(rng)) : t.add(j, i, uniform(rng)));
    }
  }
  return t;
}

/// [H Jᵀ; J −δ I]: H positive semi-definite with zero rows (every third variable has no curvature),
/// J nc × nx. The last `dependentRows` rows of J copy earlier ones, their first coefficient perturbed
/// by `perturbation` (0: exactly dependent, a rank-deficient Jacobian).
inline Triplets kkt(int nx, int nc, double delta, unsigned seed, int dependentRows = 0, double perturbation = 0.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0), coin(0.0, 1.0);
  Triplets t;
  t.n = nx + nc;
  for (int i = 0; i < nx; ++i) {
    if (i % 3 != 0) t.add(i, i, 1.0 + coin(rng));
    if (i > 0 && coin(rng) < 0.3) t.add(i, i - 1, 0.1 * uniform(rng));
  }
  std::vector<std::vector<std::pair<int, double>>> jac(nc);
  for (int r = 0; r < nc; ++r) {
    if (r >= nc - dependentRows) {
      jac[r] = jac[r - (nc - dependentRows)];
      jac[r].front().second += perturbation;
    } else {
      for (int c = 0; c < nx; ++c) {
        if (c == r % nx || coin(rng) < 0.08) jac[r].push_back({c, uniform(rng) + (c == r % nx ? 2.0 : 0.0)});
      }
    }
    for (auto [c, v] : jac[r]) t.add(nx + r, c, v);
    if (delta != 0.0) t.add(nx + r, nx + r, -delta);
  }
  return t;
}

/// S A S with S = diag(s): the same inertia (Sylvester's law of inertia), entries scaled by s_i s_j.
inline Triplets scaled(Triplets t, const std::vector<double>& s) {
  for (size_t q = 0; q < t.values.size(); ++q) t.values[q] *= s[t.rows[q]] * s[t.cols[q]];
  return t;
}

}  // namespace solo::test
