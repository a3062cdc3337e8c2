// Our sparse LDLT against a dense eigen-decomposition: inertia, rank and solution on random sparse
// symmetric indefinite, KKT-shaped, zero-diagonal, singular and nearly singular matrices.
#include "ocp/sparse_ldlt.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "../../ocp/src/sparse_ldlt_kernel.hpp"  // (the kernel's storage protocol, white-box)
#include "support/symmetric_matrices.hpp"

namespace {

using solo::test::eigenInertia;
using solo::test::Inertia;
using solo::test::kkt;
using solo::test::randomSymmetric;
using solo::test::Triplets;

// Factorises, compares the inertia with the eigenvalues' and the solution with a dense solve; returns
// the delayed pivots. Eigenvalues below eigenTol of the largest count as zero.
int expectMatchesDense(const Triplets& t, const char* what, double threshold = 0.01, double eigenTol = 1e-10) {
  SCOPED_TRACE(what);
  ocp::SparseLdlt ldlt;
  ldlt.analyse(t.n, t.rows, t.cols);
  const bool regular = ldlt.factorize(t.values, threshold);
  const Eigen::MatrixXd a = t.dense();
  const Inertia in = eigenInertia(a, eigenTol);
  EXPECT_EQ(ldlt.rank(), t.n - in.zero);
  EXPECT_EQ(regular, in.zero == 0);
  EXPECT_EQ(ldlt.negativeEigenvalues(), in.negative);
  if (in.zero > 0) return ldlt.delayedPivots();
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  Eigen::VectorXd b(t.n);
  for (int i = 0; i < t.n; ++i) b[i] = normal(rng);
  Eigen::VectorXd x = b;
  ldlt.solve(x.data());
  const Eigen::VectorXd xDense = a.fullPivLu().solve(b);
  EXPECT_LT((a * x - b).norm(), 1e-9 * (a.norm() * x.norm() + b.norm()));
  EXPECT_LT((x - xDense).norm(), 1e-8 * xDense.norm() * std::max(1.0, a.norm() * a.inverse().norm() * 1e-6));
  return ldlt.delayedPivots();
}

// ‖x̂ − x‖ / ‖x‖ of solving A x̂ = A x with the factor, x = (−1 … 1).
double roundTripError(const ocp::SparseLdlt& ldlt, const Triplets& t) {
  const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(t.n, -1.0, 1.0);
  Eigen::VectorXd y = t.dense() * x;
  ldlt.solve(y.data());
  return (y - x).norm() / x.norm();
}

}  // namespace

TEST(SparseLdlt, RandomSparseIndefiniteMatchesEigenvalues) {
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const int n = 20 + static_cast<int>(seed) * 9;
    expectMatchesDense(randomSymmetric(n, 4.0 / n, 0.3, seed), ("random n=" + std::to_string(n)).c_str());
  }
}

TEST(SparseLdlt, ZeroDiagonalNeeds2x2Pivots) {
  // [0 B; Bᵀ 0] with B square and regular: every diagonal entry is zero, inertia (m, m)
  Triplets t;
  const int m = 40;
  t.n = 2 * m;
  for (int i = 0; i < m; ++i) {
    t.add(m + i, i, 1.0 + 0.1 * i);
    if (i + 1 < m) t.add(m + i, i + 1, 0.5);
  }
  expectMatchesDense(t, "zero diagonal");
  ocp::SparseLdlt ldlt;
  ldlt.analyse(t.n, t.rows, t.cols);
  ASSERT_TRUE(ldlt.factorize(t.values));
  EXPECT_EQ(ldlt.negativeEigenvalues(), m);
}

TEST(SparseLdlt, KktShapedMatricesMatchEigenvalues) {
  for (unsigned seed = 1; seed <= 10; ++seed) {
    expectMatchesDense(kkt(60 + 5 * seed, 30 + 2 * seed, 0.0, seed), "kkt delta=0");
    expectMatchesDense(kkt(60, 40, 1e-8, seed), "kkt delta=1e-8");
  }
  // the pivot threshold Ipopt may raise (ma27_pivtol up to ma27_pivtolmax)
  expectMatchesDense(kkt(80, 50, 0.0, 99), "kkt u=0.5", 0.5);
  expectMatchesDense(kkt(80, 50, 0.0, 98), "kkt u=1e-8", 1e-8);
}

// A front that receives no delayed column is assembled from the positions the analysis precomputed;
// one that does, through a map of its variables. The same matrix both ways, each against dense.
TEST(SparseLdlt, FrontsWithAndWithoutDelayedColumnsAssembleAlike) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const Triplets t = kkt(80, 50, 0.0, 200 + seed);
    EXPECT_EQ(expectMatchesDense(t, "precomputed layout", 1e-8), 0);
    EXPECT_GT(expectMatchesDense(t, "delayed columns", 0.5), 0);
  }
}

TEST(SparseLdlt, SingularMatricesReportTheirRank) {
  // a rank-deficient Jacobian without regularisation: two zero eigenvalues
  expectMatchesDense(kkt(50, 30, 0.0, 3, 2), "kkt with dependent rows");
  // an empty row and column
  Triplets t = randomSymmetric(30, 0.15, 0.0, 5);
  Triplets cut;
  cut.n = t.n;
  for (size_t q = 0; q < t.rows.size(); ++q) {
    if (t.rows[q] != 7 && t.cols[q] != 7) cut.add(t.rows[q], t.cols[q], t.values[q]);
  }
  expectMatchesDense(cut, "empty row");
  ocp::SparseLdlt ldlt;
  ldlt.analyse(cut.n, cut.rows, cut.cols);
  EXPECT_FALSE(ldlt.factorize(cut.values));
  EXPECT_EQ(ldlt.rank(), cut.n - 1);
}

TEST(SparseLdlt, NearlySingularMatricesKeepTheirInertia) {
  // two nearly parallel constraint rows: an eigenvalue far below the others, still regular
  for (const double eps : {1e-4, 1e-6}) {
    const Triplets t = kkt(40, 20, 0.0, 11, 1, eps);
    const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(t.dense()).eigenvalues();
    const double smallest = ev.cwiseAbs().minCoeff() / ev.cwiseAbs().maxCoeff();
    ASSERT_LT(smallest, 1e-7);  // (it is nearly singular)
    expectMatchesDense(t, ("nearly singular, eps=" + std::to_string(eps)).c_str(), 0.01, 0.1 * smallest);
  }
}

TEST(SparseLdlt, DuplicatesAndBothTrianglesAreSummed) {
  Triplets t;
  t.n = 3;
  t.add(0, 0, 1.0), t.add(0, 0, 1.0);        // a₀₀ = 2
  t.add(1, 0, 0.5), t.add(0, 1, 0.5);        // a₁₀ = 1
  t.add(1, 1, -3.0), t.add(2, 2, 4.0), t.add(2, 1, 1.0);
  expectMatchesDense(t, "duplicates");
}

TEST(SparseLdlt, RefactorisationWithNewValuesAndRepeatedAnalysis) {
  const Triplets a = kkt(70, 40, 0.0, 21);
  ocp::SparseLdlt ldlt;
  ldlt.analyse(a.n, a.rows, a.cols);
  ASSERT_TRUE(ldlt.factorize(a.values));
  const long analyses = ocp::SparseLdlt::analysesOnThisThread();
  for (int round = 0; round < 3; ++round) {
    Triplets b = a;
    for (double& v : b.values) v *= 1.0 + 0.3 * round;
    ldlt.analyse(b.n, b.rows, b.cols);  // the same pattern: the cached analysis
    ASSERT_TRUE(ldlt.factorize(b.values));
    EXPECT_EQ(ldlt.negativeEigenvalues(), eigenInertia(b.dense()).negative);
  }
  EXPECT_EQ(ocp::SparseLdlt::analysesOnThisThread(), analyses);  // the same pattern and pairing: no new analysis
  ocp::SparseLdlt::forgetAnalysesOnThisThread();  // (as a benchmark of a first factorisation does)
  ocp::SparseLdlt again;
  again.analyse(a.n, a.rows, a.cols);
  ASSERT_TRUE(again.factorize(a.values));
  EXPECT_EQ(ocp::SparseLdlt::analysesOnThisThread(), analyses + 1);
  EXPECT_EQ(again.negativeEigenvalues(), eigenInertia(a.dense()).negative);
}


// The per-thread caches hold at most 256 analyses (and 32 MB): after 300 new patterns the first is
// analysed again, the last is still cached, and a factorisation whose analysis was evicted meanwhile
// is re-analysed and still exact.
TEST(SparseLdlt, TheCachesEvictTheLeastRecentlyUsedAnalysis) {
  std::vector<Triplets> all{kkt(70, 40, 0.0, 21)};
  for (int s = 1; s < 300; ++s) all.push_back(kkt(6 + s % 7, 3 + s / 7, 0.0, 1000 + s));
  ocp::SparseLdlt first;
  first.analyse(all[0].n, all[0].rows, all[0].cols);
  ASSERT_TRUE(first.factorize(all[0].values));
  for (const Triplets& t : all) {
    ocp::SparseLdlt ldlt;
    ldlt.analyse(t.n, t.rows, t.cols);
    ldlt.factorize(t.values);
  }
  long before = ocp::SparseLdlt::analysesOnThisThread();
  ocp::SparseLdlt last;
  last.analyse(all.back().n, all.back().rows, all.back().cols);
  last.factorize(all.back().values);
  EXPECT_EQ(ocp::SparseLdlt::analysesOnThisThread(), before) << "the last pattern's analysis was evicted";
  ASSERT_TRUE(first.factorize(all[0].values));  // its analyses evicted: analysed again
  EXPECT_GT(ocp::SparseLdlt::analysesOnThisThread(), before);
  EXPECT_EQ(first.negativeEigenvalues(), eigenInertia(all[0].dense()).negative);
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(all[0].n, -1.0, 2.0);
  Eigen::VectorXd x = b;
  first.solve(x.data());
  EXPECT_LT((all[0].dense() * x - b).norm(), 1e-10 * b.norm());
}
TEST(SparseLdlt, AKeptAnalysisServesDriftingValuesUntilItsPairingFails) {
  // The multiplier rows (zero diagonals) are paired with a neighbour. Values that drift change which
  // neighbour is largest (a fresh object pairs them anew: new analyses), not that the kept pairs hold:
  // the object that factorised before keeps its analysis, with the right inertia and solution.
  const Triplets a = kkt(60, 30, 0.0, 33);
  ocp::SparseLdlt kept;
  kept.analyse(a.n, a.rows, a.cols);
  ASSERT_TRUE(kept.factorize(a.values, 1e-8));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> drift(0.5, 1.5);
  long keptAnalyses = 0, freshAnalyses = 0;
  for (int round = 0; round < 8; ++round) {
    Triplets b = a;
    for (double& v : b.values) v *= drift(rng);
    long before = ocp::SparseLdlt::analysesOnThisThread();
    ASSERT_TRUE(kept.factorize(b.values, 1e-8));
    keptAnalyses += ocp::SparseLdlt::analysesOnThisThread() - before;
    EXPECT_EQ(kept.negativeEigenvalues(), eigenInertia(b.dense()).negative) << round;
    EXPECT_LT(roundTripError(kept, b), 1e-8) << round;
    ocp::SparseLdlt fresh;
    fresh.analyse(b.n, b.rows, b.cols);
    before = ocp::SparseLdlt::analysesOnThisThread();
    ASSERT_TRUE(fresh.factorize(b.values, 1e-8));
    freshAnalyses += ocp::SparseLdlt::analysesOnThisThread() - before;
  }
  EXPECT_EQ(keptAnalyses, 0);
  EXPECT_GT(freshAnalyses, 0);  // (the drift does change the pairing a fresh start picks)
  // Curvatures that vanish make new weak diagonals, unpaired in the kept analysis: a new one, still right.
  Triplets d = a;
  for (size_t t = 0; t < d.values.size(); ++t) {
    if (d.rows[t] == d.cols[t] && d.rows[t] < 60) d.values[t] = 0.0;
  }
  const long before = ocp::SparseLdlt::analysesOnThisThread();
  const bool regular = kept.factorize(d.values, 1e-8);
  EXPECT_GT(ocp::SparseLdlt::analysesOnThisThread(), before);
  const Inertia in = eigenInertia(d.dense());
  EXPECT_EQ(kept.rank(), d.n - in.zero);
  EXPECT_EQ(regular, in.zero == 0);
  EXPECT_EQ(kept.negativeEigenvalues(), in.negative);
}

// An inequality's slack row (its only neighbour: its multiplier) whose diagonal Σ = z/s collapses, as
// near an Ipopt solve's end, is paired by a front's 2×2 search with that multiplier: the kept analysis
// stays (the offline plan's second analysis was one such row), the inertia and solution still right.
TEST(SparseLdlt, AKeptAnalysisServesASlackRowGrownWeak) {
  Triplets a = kkt(60, 30, 0.0, 41);
  a.n += 30;
  for (int r = 0; r < 30; ++r) a.add(90 + r, 90 + r, 1.0), a.add(90 + r, 60 + r, -1.0);
  ocp::SparseLdlt kept;
  kept.analyse(a.n, a.rows, a.cols);
  ASSERT_TRUE(kept.factorize(a.values, 1e-8));
  Triplets b = a;
  for (size_t t = 0; t < b.values.size(); ++t) {
    if (b.rows[t] == b.cols[t] && b.rows[t] >= 90 && b.rows[t] % 3 == 0) b.values[t] = 1e-12;
  }
  const long before = ocp::SparseLdlt::analysesOnThisThread();
  ASSERT_TRUE(kept.factorize(b.values, 1e-8));
  EXPECT_EQ(ocp::SparseLdlt::analysesOnThisThread(), before);
  EXPECT_EQ(kept.negativeEigenvalues(), eigenInertia(b.dense()).negative);
  EXPECT_LT(roundTripError(kept, b), 1e-8);
}

TEST(SparseLdlt, BadInputIsAnErrorNamingIt) {
  ocp::SparseLdlt ldlt;
  try {
    ldlt.analyse(3, {0, 5}, {0, 1});
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("entry 1 at (5, 1) is outside the order 3"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ldlt.analyse(0, {}, {}), std::invalid_argument);
  ldlt.analyse(2, {0, 1}, {0, 1});
  EXPECT_THROW(ldlt.factorize({1.0}), std::invalid_argument);
  EXPECT_THROW(ldlt.factorize({1.0, 2.0}, 0.0), std::invalid_argument);
  try {
    ldlt.factorize({1.0, std::nan("")});
    FAIL() << "a NaN was factorised";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("entry 1 at (1, 1) is nan"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ldlt.factorize({std::numeric_limits<double>::infinity(), 1.0}), std::invalid_argument);
}

// Delayed pivots can make the factor need more integers and fewer reals than the analysis' layout
// without delays: this matrix at u = 0.5 has a layout of 62 reals and 51 integers, and a factor of 60
// and 52. Storage resized to the last request alone alternated between the two for ever. The kernel's
// requests, then SparseLdlt's three passes (its storage only grows).
TEST(SparseLdlt, DelaysThatShrinkTheFactorStillTerminate) {
  const Triplets t = randomSymmetric(12, 2.5 / 12, 0.2, 15);
  const auto pattern = ocp::ldlt::patternOf(t.n, static_cast<long>(t.rows.size()), t.rows.data(), t.cols.data(), 0);
  std::vector<double> reals(62);
  std::vector<int> ints(52);
  auto request = [&](long lreals, long lints) {
    return ocp::ldlt::factorize(pattern, t.values.data(), 0.5, reals.data(), lreals, ints.data(), lints);
  };
  ocp::ldlt::Result r = request(0, 0);  // the layout without delays
  EXPECT_FALSE(r.stored);
  EXPECT_EQ(r.reals, 62);
  EXPECT_EQ(r.ints, 51);
  r = request(62, 51);  // the delays: fewer reals, more integers
  EXPECT_FALSE(r.stored);
  EXPECT_EQ(r.reals, 60);
  EXPECT_EQ(r.ints, 52);
  r = request(60, 52);  // the last request alone: the layout's 62 reals missing again
  EXPECT_FALSE(r.stored);
  EXPECT_EQ(r.reals, 62);
  EXPECT_TRUE(request(62, 52).stored);  // the larger of each

  ocp::SparseLdlt ldlt;
  ldlt.analyse(t.n, t.rows, t.cols);
  const long before = ocp::SparseLdlt::factorisationsOnThisThread();
  ASSERT_TRUE(ldlt.factorize(t.values, 0.5));
  EXPECT_EQ(ocp::SparseLdlt::factorisationsOnThisThread() - before, 3);
  EXPECT_EQ(ldlt.factorEntries(), 60);
  EXPECT_EQ(ldlt.negativeEigenvalues(), eigenInertia(t.dense()).negative);
  EXPECT_LT(roundTripError(ldlt, t), 1e-12);
}

// A failed factorisation leaves no factor behind: a solve refuses instead of using a stale one.
TEST(SparseLdlt, AFailedFactorisationLeavesNoFactor) {
  const Triplets t = kkt(20, 8, 0.0, 4);
  ocp::SparseLdlt ldlt;
  ldlt.analyse(t.n, t.rows, t.cols);
  ldlt.factorize(t.values);
  std::vector<double> bad = t.values;
  bad[3] = std::nan("");
  EXPECT_THROW(ldlt.factorize(bad), std::invalid_argument);
  std::vector<double> rhs(t.n, 1.0);
  EXPECT_THROW(ldlt.solve(rhs.data()), std::logic_error);
}

namespace {

// One matrix of the randomised suite: its family, the matrix, and the inertia it must report (that of
// the unscaled matrix for the scaled family: Sylvester's law), unless its spectrum has eigenvalues
// between 1e-10 and 1e-7 of the largest, where a zero and a tiny pivot are not told apart.
struct SuiteCase {
  int family;
  Triplets t;
  Inertia expected;
  bool ambiguous;
};

constexpr const char* kFamilies[] = {"random sparse indefinite", "KKT, zero (2,2) block", "rank-deficient Jacobian",
                                     "scaled 1e±6"};

SuiteCase suiteCase(int family, unsigned seed) {
  std::mt19937 rng(seed);
  auto uniformInt = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto base = [&](int which) {
    if (which == 0) {
      const int n = uniformInt(5, 120);
      return randomSymmetric(n, uniformInt(1, 6) / static_cast<double>(n), 0.9 * unit(rng), seed);
    }
    const int nx = uniformInt(6, 80), nc = uniformInt(1, nx);
    return which == 1 ? kkt(nx, nc, 0.0, seed) : kkt(nx, std::max(nc, 4), 0.0, seed, uniformInt(1, 3));
  };
  SuiteCase c{family, family < 3 ? base(family) : base(uniformInt(0, 1)), {}, false};
  const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(c.t.dense()).eigenvalues().cwiseAbs();
  const double largest = ev.maxCoeff();
  for (int i = 0; i < ev.size(); ++i) c.ambiguous = c.ambiguous || (ev[i] > 1e-10 * largest && ev[i] < 1e-7 * largest);
  c.expected = eigenInertia(c.t.dense(), 1e-10);
  if (family == 3) {
    std::vector<double> s(c.t.n);
    for (double& si : s) si = std::pow(10.0, -6.0 + 12.0 * unit(rng));
    c.t = solo::test::scaled(c.t, s);
  }
  return c;
}

double infNorm(const Eigen::MatrixXd& a) { return a.cwiseAbs().rowwise().sum().maxCoeff(); }

}  // namespace

// Thousands of matrices the solver was not tuned on (four families, 300 seeds each), against dense
// Eigen. Each matrix is factorised by one object at u = 1e-8, 0.01 and 0.5 in turn, as Ipopt raises its
// pivot threshold: the later factorisations keep the storage and analysis of the earlier ones.
// - A regular matrix: the inertia exactly; the normwise backward error η = ‖A x − b‖∞ / (‖A‖∞ ‖x‖∞ +
//   ‖b‖∞) of a solve with a random b ≤ 1e-13 at u ≥ 0.01, and at u = 1e-8 (Ipopt's ma27_pivtol: element
//   growth unbounded, and Ipopt refines iteratively) after one step of iterative refinement; the
//   componentwise one (Oettli–Prager, max_i |r_i| / (|A| |x| + |b|)_i: what the 1e±6 scaling would hide
//   from η) after that step ≤ 1e-12 (it is about 3e-16).
// - A singular matrix (the random family's are often structurally singular, the rank-deficient family's
//   always): a consistent b = A x₀ solved to the same normwise bounds (1e-12 refined at u = 1e-8; not
//   componentwise: the solution with the zero pivots' components 0 is one of many). Its rank is
//   found when the cancellation leaves a pivot below 1e-14 of its row's largest entry of A; rounding of
//   grown entries can leave more, a tiny pivot instead of a zero one, as MA27 (which declares only exact
//   zeros) would. The rates are printed; the floors asserted (90 % at u = 1e-8, 98 % above) guard them.
// - A spectrum with eigenvalues between 1e-10 and 1e-7 of the largest (zero or not: undecidable) is
//   skipped, under 5 % of the matrices.
TEST(SparseLdlt, ARandomisedSuiteMatchesDenseEigen) {
  constexpr int kSeeds = 300;
  const double thresholds[] = {1e-8, 0.01, 0.5};
  struct Tally {
    int ambiguous = 0, regular = 0, singular = 0, rankFound = 0, delayed = 0;
    double worstEta = 0.0, worstRefined = 0.0, worstComponentwise = 0.0, slowest = 0.0;
  } tally[4][3];
  std::mt19937 rhsRng(99);
  std::normal_distribution<double> normal;
  for (int family = 0; family < 4; ++family) {
    for (unsigned seed = 1; seed <= kSeeds; ++seed) {
      const SuiteCase c = suiteCase(family, 7919 * seed + family);
      const Eigen::MatrixXd a = c.t.dense();
      const bool singular = c.expected.zero > 0;
      Eigen::VectorXd b(c.t.n);
      for (int i = 0; i < c.t.n; ++i) b[i] = normal(rhsRng);
      if (singular) b = a * b;  // consistent
      ocp::SparseLdlt ldlt;
      ldlt.analyse(c.t.n, c.t.rows, c.t.cols);
      for (int k = 0; k < 3; ++k) {
        Tally& tl = tally[family][k];
        SCOPED_TRACE(std::string(kFamilies[family]) + ", seed " + std::to_string(seed) + ", u " + std::to_string(thresholds[k]));
        const auto start = std::chrono::steady_clock::now();
        const bool regular = ldlt.factorize(c.t.values, thresholds[k]);  // (throws if its storage did not settle)
        tl.slowest = std::max(tl.slowest, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
        tl.delayed += ldlt.delayedPivots() > 0;
        if (c.ambiguous) {
          ++tl.ambiguous;
          continue;
        }
        if (singular) {
          ++tl.singular;
          tl.rankFound += !regular && ldlt.rank() == c.t.n - c.expected.zero && ldlt.negativeEigenvalues() == c.expected.negative;
        } else {
          ++tl.regular;
          EXPECT_TRUE(regular);
          EXPECT_EQ(ldlt.negativeEigenvalues(), c.expected.negative);
        }
        Eigen::VectorXd x = b;
        ldlt.solve(x.data());
        auto eta = [&](const Eigen::VectorXd& y) {
          return (a * y - b).lpNorm<Eigen::Infinity>() / (infNorm(a) * y.lpNorm<Eigen::Infinity>() + b.lpNorm<Eigen::Infinity>());
        };
        const double e = eta(x);
        Eigen::VectorXd correction = b - a * x;  // one step of iterative refinement
        ldlt.solve(correction.data());
        x += correction;
        const double refined = eta(x);
        const Eigen::ArrayXd scale = (a.cwiseAbs() * x.cwiseAbs() + b.cwiseAbs()).array();
        const double componentwise = ((a * x - b).array().abs() / scale.max(1e-300)).maxCoeff();
        tl.worstEta = std::max(tl.worstEta, e);
        tl.worstRefined = std::max(tl.worstRefined, refined);
        if (!singular) tl.worstComponentwise = std::max(tl.worstComponentwise, componentwise);
        if (thresholds[k] >= 0.01) {
          EXPECT_LT(e, 1e-13);
        } else {  // (on a singular matrix a rounding-sized pivot where a zero belongs slows the refinement)
          EXPECT_LT(refined, singular ? 1e-12 : 1e-13) << "unrefined " << e;
        }
        if (!singular) {
          EXPECT_LT(componentwise, 1e-12);
        }
      }
    }
  }
  int cases = 0, ambiguous = 0;
  std::printf("family                      u      : regular singular (rank found) ambiguous delayed  worst eta (refined, componentwise)  slowest\n");
  for (int family = 0; family < 4; ++family) {
    for (int k = 0; k < 3; ++k) {
      const Tally& tl = tally[family][k];
      cases += tl.regular + tl.singular + tl.ambiguous, ambiguous += tl.ambiguous;
      std::printf("%-26s  %-6g : %7d %8d (%10d) %9d %7d  %.1e (%.1e, %.1e)  %4.0f us\n", kFamilies[family], thresholds[k],
                  tl.regular, tl.singular, tl.rankFound, tl.ambiguous, tl.delayed, tl.worstEta, tl.worstRefined,
                  tl.worstComponentwise, 1e6 * tl.slowest);
      EXPECT_GE(tl.rankFound, (thresholds[k] < 0.01 ? 0.90 : 0.98) * tl.singular) << kFamilies[family] << " u " << thresholds[k];
    }
  }
  EXPECT_LT(ambiguous, cases / 20);
}
