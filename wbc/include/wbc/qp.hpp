#pragma once
// A small dense convex QP solver for the whole-body control (the paper's eq. 6–8: 18 variables).
#include <Eigen/Cholesky>
#include <Eigen/Core>

namespace wbc {

inline constexpr int kMaxQpVariables = 18;
inline constexpr int kMaxQpConstraints = 48;
using QpMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxQpVariables, kMaxQpVariables>;
using QpVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxQpVariables, 1>;
/// Constraint normals as columns (n × m).
using QpConstraints = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxQpVariables, kMaxQpConstraints>;
using QpBounds = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxQpConstraints, 1>;

/// InvalidInput: a NaN or infinite entry in the problem (nothing is solved).
enum class QpStatus { Optimal, Infeasible, NotConvex, MaxIterations, InvalidInput };
const char* toString(QpStatus s);

/// min ½ xᵀGx + gᵀx  subject to  Eᵀx = e (equalities),  Cᵀx ≥ c (inequalities), G symmetric positive
/// definite; normals are the columns of E and C. Goldfarb and Idnani's dual active-set method: from the
/// unconstrained minimum −G⁻¹g, add the most violated constraint by a primal–dual step, dropping any
/// active inequality whose multiplier would turn negative; every iterate is dual feasible, so it needs no
/// feasible starting point. Linearly dependent constraints are handled by pure dual steps; an
/// inconsistent set ends as Infeasible. Multipliers satisfy Gx + g = E λ + C μ, μ ≥ 0. No allocation.
class QpSolver {
 public:
  QpStatus solve(const QpMatrix& G, const QpVector& g, const QpConstraints& E, const QpBounds& e, const QpConstraints& C,
                 const QpBounds& c);
  const QpVector& x() const { return x_; }
  const QpBounds& equalityMultipliers() const { return lambda_; }
  const QpBounds& inequalityMultipliers() const { return mu_; }
  int iterations() const { return iterations_; }
  /// Tolerance on constraint violation (relative to the constraint's scale).
  double tolerance = 1e-10;

 private:
  // primal direction z and dual direction r for adding the normal n to the active set
  void step(const QpVector& n, QpVector& z, QpBounds& r);
  void drop(int position);

  Eigen::LLT<QpMatrix> lltG_;
  QpMatrix Ginv_;
  QpConstraints N_;            // active normals
  QpConstraints GN_;           // G⁻¹ N, kept with N
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxQpConstraints, kMaxQpConstraints> M_;  // Nᵀ G⁻¹ N
  QpVector Gn_;                // G⁻¹ n of the constraint being added
  QpBounds u_;                 // their multipliers
  Eigen::Matrix<int, Eigen::Dynamic, 1, 0, kMaxQpConstraints, 1> active_;  // constraint ids (≥ 0 eq, < 0: −1 − ineq)
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxQpConstraints, 1> sign_;  // −1 for a flipped equality
  QpVector x_;
  QpBounds lambda_, mu_;
  int iterations_ = 0;
};

}  // namespace wbc
