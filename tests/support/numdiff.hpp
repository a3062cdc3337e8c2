#pragma once
// Central finite differences shared by every derivative test: step ∛ε scaled, error O(h²).
#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <type_traits>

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

/// d/dt of f at 0 by Richardson extrapolation of two central differences (steps h and h/2): O(h⁴).
template <class F>
auto richardsonDerivative(F f, double h) {
  using T = std::decay_t<decltype(f(h))>;
  const T d1 = (f(h) - f(-h)) / (2.0 * h);
  const T d2 = (f(h / 2) - f(-h / 2)) / h;
  return T((4.0 * d2 - d1) / 3.0);
}

}  // namespace testing_support
