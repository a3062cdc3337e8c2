#pragma once
// Our sparse symmetric indefinite factorisation: the linear solver of Ipopt's KKT systems.
#include <memory>
#include <vector>

namespace ocp {

namespace ldlt {
struct Pattern;
}

/// P A Pᵀ = L D Lᵀ for a sparse symmetric (indefinite, possibly singular) matrix A of order n: L unit
/// lower triangular, D block diagonal with 1×1 and 2×2 blocks, P the fill-reducing order (AMD) refined by
/// the pivoting. Multifrontal: supernodes of the elimination tree (relaxed amalgamation) are dense fronts
/// factored with threshold pivoting (a 1×1 pivot if |d| ≥ u·max|column|, else a 2×2 block passing the
/// same test on its inverse); a column no pivot accepts is delayed to the parent front. D gives the
/// inertia; pivots below 1e-14 of their row's largest entry are zero (rank deficiency).
///
/// The order: AMD on the graph where each weak diagonal (|a_ii| < u max_j |a_ij|) is paired with its
/// largest free neighbour (one vertex, one front: a 2×2 pivot is at hand for the multiplier rows of a
/// KKT matrix). Non-finite values are an error naming the entry.
/// Model/data split: the pattern and its analyses (one per pairing of weak diagonals) are immutable and
/// cached per thread, so a repeated matrix costs no analysis; factorize() and solve() work in this
/// object's storage and a per-thread workspace (no allocation once the sizes are reached).
class SparseLdlt {
 public:
  SparseLdlt();
  ~SparseLdlt();
  /// The pattern: triplets (0-based), either triangle, (i, j) and (j, i) the same entry, duplicates summed.
  void analyse(int n, const std::vector<int>& rows, const std::vector<int>& cols);
  /// Factorises with the values of the triplets; threshold u in (0, 0.5]. False if A is singular
  /// (then solve() gives the solution with the zero pivots' components set to 0). Successive calls keep
  /// the analysis of the first while its pairing holds (every weak diagonal paired, with at least 1e-3 of
  /// its row's largest entry): values that drift, as in an Ipopt solve, are not re-analysed.
  bool factorize(const std::vector<double>& values, double threshold = 0.01);
  void solve(double* rhs) const;  ///< in place, A x = b
  int negativeEigenvalues() const { return negative_; }
  int rank() const { return rank_; }
  int delayedPivots() const { return delayed_; }  ///< columns passed to a parent front (all fronts)
  int fronts() const { return fronts_; }          ///< supernodes of the assembly tree
  long factorEntries() const { return factorEntries_; }  ///< reals stored by the factor
  /// Symbolic analyses computed on this thread so far (a pattern and pairing seen before costs none).
  static long analysesOnThisThread();
  /// Empties this thread's caches of patterns and analyses (benchmarks of a first factorisation).
  static void forgetAnalysesOnThisThread();
  /// Numeric factorisations run on this thread so far (Ipopt's included: its inertia corrections repeat them).
  static long factorisationsOnThisThread();

 private:
  std::shared_ptr<const ldlt::Pattern> pattern_;
  std::vector<double> reals_;
  std::vector<int> ints_;
  mutable std::vector<double> work_;
  int negative_ = 0, rank_ = 0, delayed_ = 0, fronts_ = 0;
  long factorEntries_ = 0;
  long keptAnalysis_ = 0;  // serial of the analysis the last factorisation used (0: none)
};

/// Registers SparseLdlt as the MA27 of Debian's Ipopt (its HSL loader's LSL_setMA27 hook): Ipopt's
/// option linear_solver "ma27" then calls our analysis, factorisation and solve, with the factor held in
/// Ipopt's own arrays (reentrant: Ipopt applications in different threads solve at once). Idempotent.
void registerIpoptLinearSolver();

/// A symmetric matrix as triplets (0-based, one triangle).
struct KktMatrix {
  int n = 0;
  std::vector<int> rows, cols;
  std::vector<double> values;
};
/// Copies the next matrix Ipopt asks our solver to factorise on this thread into `into` (then stops;
/// nullptr cancels): the real KKT systems, for benchmarks and tests.
void captureNextIpoptKkt(KktMatrix* into);

}  // namespace ocp
