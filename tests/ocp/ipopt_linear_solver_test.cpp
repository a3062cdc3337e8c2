// Our sparse LDLT in Ipopt's MA27 slot, called through libipopt's own MA27 entry points (ma27id_,
// ma27ad_, ma27bd_, ma27cd_: Ipopt's HSL loader forwards them to the functions we registered) the way
// Ipopt 3.11's Ma27TSolverInterface drives them: its array sizes, its growth on IFLAG −3 / −4, its
// raising of CNTL(1) (IncreaseQuality), the flags it acts on.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "ocp/sparse_ldlt.hpp"
#include "support/symmetric_matrices.hpp"

extern "C" {
void ma27id_(int* icntl, double* cntl);
void ma27ad_(int* n, int* nz, const int* irn, const int* icn, int* iw, int* liw, int* ikeep, int* iw1, int* nsteps,
             int* iflag, int* icntl, double* cntl, int* info, double* ops);
void ma27bd_(int* n, int* nz, const int* irn, const int* icn, double* a, int* la, int* iw, int* liw, int* ikeep,
             int* nsteps, int* maxfrt, int* iw1, int* icntl, double* cntl, int* info);
void ma27cd_(int* n, double* a, int* la, int* iw, int* liw, double* w, int* maxfrt, double* rhs, int* iw1, int* nsteps,
             int* icntl, double* cntl);
}

namespace {

using solo::test::eigenInertia;
using solo::test::Inertia;
using solo::test::Triplets;

/// The calls, arrays and rules of Ipopt 3.11's Ma27TSolverInterface, with its option defaults
/// (ma27_pivtol 1e-8, ma27_pivtolmax 1e-4, ma27_la_init_factor and ma27_liw_init_factor 5,
/// ma27_meminc_factor 10); `exact` allocates exactly what INFO(2) asks for instead (a stricter caller).
struct IpoptsMa27 {
  explicit IpoptsMa27(const Triplets& t, bool exactSizes = false) : exact(exactSizes), n(t.n), nz(static_cast<int>(t.rows.size())) {
    ocp::registerIpoptLinearSolver();
    for (size_t q = 0; q < t.rows.size(); ++q) irn.push_back(t.rows[q] + 1), jcn.push_back(t.cols[q] + 1);
    ma27id_(icntl, cntl);
    icntl[0] = icntl[1] = 0;  // (Ipopt silences MA27's streams)
  }
  int analyse() {
    liw = static_cast<int>(2.0 * (2 * nz + 3 * n + 1));
    iw.assign(liw, 0);
    ikeep.assign(3 * n, 0);
    std::vector<int> iw1(2 * n);
    int iflag = 0;
    double ops = 0.0;
    ma27ad_(&n, &nz, irn.data(), jcn.data(), iw.data(), &liw, ikeep.data(), iw1.data(), &nsteps, &iflag, icntl, cntl, info, &ops);
    if (info[0] != 0) return info[0];
    liw = static_cast<int>(5.0 * info[5]);
    la = std::max(nz, static_cast<int>(5.0 * info[4]));
    iw.assign(liw, 0), a.assign(la, 0.0);
    return 0;
  }
  // MA27BD with the values (given again after each growth, as Ipopt's TSymLinearSolver does); the flag
  // it ends with, and in `calls` how many calls that took.
  int factorize(const std::vector<double>& values, int* calls) {
    *calls = 0;
    flags.clear();
    for (;;) {
      std::copy(values.begin(), values.end(), a.begin());
      cntl[0] = pivtol;
      std::vector<int> iw1(2 * n);
      ma27bd_(&n, &nz, irn.data(), jcn.data(), a.data(), &la, iw.data(), &liw, ikeep.data(), &nsteps, &maxfrt, iw1.data(), icntl,
              cntl, info);
      ++*calls;
      flags.push_back(info[0]);
      if (info[0] != -3 && info[0] != -4) return info[0];
      EXPECT_GT(info[1], info[0] == -3 ? liw : la) << "asked for no more than it has";
      if (exact) {
        (info[0] == -3 ? liw : la) = info[1];
      } else if (info[0] == -3) {
        liw = static_cast<int>(10.0 * info[1]), la = static_cast<int>(10.0 * la);
      } else {
        liw = static_cast<int>(10.0 * liw), la = static_cast<int>(10.0 * info[1]);
      }
      iw.assign(liw, 0), a.assign(la, 0.0);
      if (*calls > 10) return info[0];
    }
  }
  std::vector<double> solve(std::vector<double> rhs) {
    std::vector<double> w(maxfrt);
    std::vector<int> iw1(nsteps);
    ma27cd_(&n, a.data(), &la, iw.data(), &liw, w.data(), &maxfrt, rhs.data(), iw1.data(), &nsteps, icntl, cntl);
    return rhs;
  }
  bool increaseQuality() {  // Ipopt's IncreaseQuality: u ← min(u_max, u^0.75)
    if (pivtol == pivtolmax) return false;
    pivtol = std::min(pivtolmax, std::pow(pivtol, 0.75));
    return true;
  }

  bool exact;
  int n, nz;
  std::vector<int> irn, jcn, iw, ikeep;
  std::vector<int> flags;  // INFO(1) of each MA27BD call of the last factorize
  std::vector<double> a;
  int icntl[30] = {}, info[20] = {};
  double cntl[5] = {};
  int la = 0, liw = 0, nsteps = 0, maxfrt = 0;
  double pivtol = 1e-8, pivtolmax = 1e-4;
};

double relativeResidual(const Triplets& t, const std::vector<double>& x, const Eigen::VectorXd& b) {
  const Eigen::VectorXd xv = Eigen::Map<const Eigen::VectorXd>(x.data(), t.n);
  return (t.dense() * xv - b).norm() / (t.dense().norm() * xv.norm() + b.norm());
}

std::vector<double> asVector(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

}  // namespace

TEST(IpoptLinearSolver, Ma27IdSetsMa27sDefaults) {
  ocp::registerIpoptLinearSolver();
  int icntl[30];
  double cntl[5];
  std::fill(icntl, icntl + 30, -99);
  std::fill(cntl, cntl + 5, -99.0);
  ma27id_(icntl, cntl);
  EXPECT_EQ(icntl[0], 6);
  EXPECT_EQ(icntl[1], 6);
  EXPECT_EQ(icntl[2], 0);
  EXPECT_EQ(cntl[0], 0.1);
  EXPECT_EQ(cntl[1], 1.0);
  EXPECT_EQ(cntl[2], 0.0);
}

TEST(IpoptLinearSolver, TheAnalysisFlagsBadSizesAndIndicesAsMa27Does) {
  Triplets t = solo::test::kkt(10, 4, 0.0, 1);
  {
    IpoptsMa27 m(t);
    m.n = 0;
    EXPECT_EQ(m.analyse(), -1);
    EXPECT_EQ(m.info[1], 0);
    IpoptsMa27 negative(t);
    negative.nz = -1;
    EXPECT_EQ(negative.analyse(), -2);
    EXPECT_EQ(negative.info[1], -1);
  }
  IpoptsMa27 m(t);
  m.irn[3] = 0, m.jcn[5] = t.n + 1, m.irn[7] = -2, m.jcn[7] = t.n + 5;  // three entries, four indices
  EXPECT_EQ(m.analyse(), 1);  // (Ipopt: "the index of a matrix is out of range", a fatal error)
  EXPECT_EQ(m.info[1], 3);
}

// The pivot threshold as Ipopt raises it (1e-8, 1e-6, 3.2e-5, 1e-4) on the same values: each
// factorisation has the inertia of the dense eigenvalues and, with one step of iterative refinement,
// solves to 1e-14; at most two calls for memory.
TEST(IpoptLinearSolver, IpoptsSequenceFactorisesSolvesAndRaisesThePivotThreshold) {
  int regular = 0;
  for (unsigned seed = 1; regular < 20; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const Triplets t = solo::test::kkt(30 + seed, 10 + seed, 0.0, 500 + seed);
    const Inertia in = eigenInertia(t.dense());
    if (in.zero > 0) continue;  // (a zero-curvature direction in the null space of J)
    ++regular;
    IpoptsMa27 m(t);
    ASSERT_EQ(m.analyse(), 0);
    const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(t.n, -1.0, 2.0);
    std::vector<double> thresholds;
    do {
      int calls = 0;
      ASSERT_EQ(m.factorize(t.values, &calls), 0);
      EXPECT_LE(calls, 3);
      EXPECT_EQ(m.info[14], in.negative);
      std::vector<double> x = m.solve(asVector(b));  // and one step of iterative refinement, as Ipopt's
      const Eigen::VectorXd r = b - t.dense() * Eigen::Map<const Eigen::VectorXd>(x.data(), t.n);
      const std::vector<double> dx = m.solve(asVector(r));
      for (int i = 0; i < t.n; ++i) x[i] += dx[i];
      EXPECT_LT(relativeResidual(t, x, b), 1e-14);
      thresholds.push_back(m.pivtol);
    } while (m.increaseQuality());
    EXPECT_EQ(thresholds.size(), 4u);
    EXPECT_EQ(thresholds.back(), 1e-4);
  }
}

// A caller that allocates exactly what INFO(2) asks for: starting from almost nothing, the integers,
// then the reals, then (the delayed pivots need more integers: this matrix at u = 0.5) the integers
// again, then the factor: four calls, and the flags say which array was short.
TEST(IpoptLinearSolver, MoreMemoryIsAskedForUntilItFits) {
  const Triplets t = solo::test::randomSymmetric(12, 2.5 / 12, 0.2, 15);
  IpoptsMa27 m(t, true);
  ASSERT_EQ(m.analyse(), 0);
  m.la = m.nz + 1, m.liw = 3;
  m.iw.assign(m.liw, 0), m.a.assign(m.la, 0.0);
  m.pivtol = 0.5;
  int calls = 0;
  EXPECT_EQ(m.factorize(t.values, &calls), 0);
  EXPECT_EQ(m.flags, (std::vector<int>{-3, -4, -3, 0}));
  EXPECT_EQ(m.info[14], eigenInertia(t.dense()).negative);
  const Eigen::VectorXd b = Eigen::VectorXd::Ones(t.n);
  EXPECT_LT(relativeResidual(t, m.solve(asVector(b)), b), 1e-13);
}

// Exactly singular: IFLAG 3 with INFO(2) the rank (Ipopt: SYMSOLVER_SINGULAR, it perturbs), and a
// consistent system still solved.
TEST(IpoptLinearSolver, ASingularMatrixIsFlaggedWithItsRank) {
  const Triplets t = solo::test::kkt(50, 30, 0.0, 3, 2);  // two dependent Jacobian rows
  const Inertia in = eigenInertia(t.dense());
  ASSERT_GE(in.zero, 2);
  IpoptsMa27 m(t);
  ASSERT_EQ(m.analyse(), 0);
  int calls = 0;
  EXPECT_EQ(m.factorize(t.values, &calls), 3);
  EXPECT_EQ(m.info[1], t.n - in.zero);
  EXPECT_EQ(m.info[14], in.negative);
  const Eigen::VectorXd b = t.dense() * Eigen::VectorXd::LinSpaced(t.n, -1.0, 1.0);
  EXPECT_LT(relativeResidual(t, m.solve(asVector(b)), b), 1e-12);
}

TEST(IpoptLinearSolver, ANonFiniteValueIsFlaggedWithItsEntry) {
  Triplets t = solo::test::kkt(10, 4, 0.0, 2);
  IpoptsMa27 m(t);
  ASSERT_EQ(m.analyse(), 0);
  for (const double bad : {std::nan(""), std::numeric_limits<double>::infinity()}) {
    std::vector<double> values = t.values;
    values[5] = bad;
    int calls = 0;
    EXPECT_EQ(m.factorize(values, &calls), -7);  // (Ipopt: a fatal error of the linear solver)
    EXPECT_EQ(m.info[1], 6);
  }
}
