#pragma once
// Central finite differences shared by every derivative test: step ∛ε scaled, error O(h²).
#include <Eigen/Core>
#include <cmath>
#include <limits>

namespace testing_support {

inline double centralStep() { return std::cbrt(std::numeric_limits<double>::epsilon()); }

/// d f / d x at x, where `f(k, h)` returns the value with the k-th tangent coordinate moved by h
/// (so manifold arguments perturb through their own retraction).
template <class PerturbedF>
Eigen::MatrixXd centralJacobian(PerturbedF f, int n, double h = centralStep()) {
  const Eigen::VectorXd f0 = f(0, 0.0);
  Eigen::MatrixXd J(f0.size(), n);
  for (int k = 0; k < n; ++k) J.col(k) = (f(k, h) - f(k, -h)) / (2.0 * h);
  return J;
}

/// The same for a function of a plain vector.
template <class F>
Eigen::MatrixXd centralJacobianOf(F f, const Eigen::VectorXd& x, double h = centralStep()) {
  return centralJacobian(
      [&](int k, double step) {
        Eigen::VectorXd xp = x;
        xp[k] += step;
        return Eigen::VectorXd(f(xp));
      },
      static_cast<int>(x.size()), h);
}

}  // namespace testing_support
