// SparseLdlt in Ipopt's MA27 slot. The contract (Ipopt's Ma27TSolverInterface): MA27AD analyses the
// pattern and asks for INFO(5) reals and INFO(6) integers (Ipopt allocates ma27_la_init_factor and
// ma27_liw_init_factor times that); MA27BD factorises with the values in A(1:NZ) and the pivot
// threshold CNTL(1), reporting INFO(15) negative eigenvalues, IFLAG 3 with INFO(2) the rank when
// singular, −3 / −4 with INFO(2) the integers / reals needed when a delayed pivot outgrew the arrays
// (Ipopt then grows both by ma27_meminc_factor and gives the values again); MA27CD solves with what
// MA27BD left in A and IW. IW is re-allocated between analysis and factorisation; IKEEP and NSTEPS
// persist. Here IKEEP(1:3) holds the serial number of the pattern (a per-thread cache), IKEEP(4:5) that
// of the analysis the solve's factorisations keep while its pairing holds (one Ipopt solve, so the
// result depends on that solve alone), A(NZ+1:) the factor and IW its integer part, prefixed by NZ.
//
// The flags, as MA27's: INFO(1) = −1 (N < 1, INFO(2) = N), −2 (NZ < 0, INFO(2) = NZ), +1 from MA27AD
// (INFO(2) entries out of range: refused, where MA27 would ignore them; Ipopt stops on any nonzero flag
// of the analysis), −3 / −4, +3. Ours: −7 a non-finite value (INFO(2) its 1-based entry; MA27 has no
// such check), −8 a factorisation that cannot be stored (a front beyond 46 340 rows, memory, a need
// beyond 2³¹/16 that Ipopt's growth would overflow). Ignored:
// ICNTL (MA27's printing: we print nothing), IFLAG on entry to MA27AD (a pivot order of the caller's:
// ours is always AMD with the pairing), CNTL(2) (fronts are always dense), CNTL(3) (MA27's absolute
// zero-pivot bound: ours is relative, 1e-14 of the row's largest entry). CNTL(1) is clamped to
// [1e-12, 0.5] (MA27 treats values above 0.5 as 0.5).
#include <coin/IpoptConfig.h>
#include <coin/HSLLoader.h>

#include <algorithm>
#include <mutex>

#include "ocp/sparse_ldlt.hpp"
#include "sparse_ldlt_kernel.hpp"

namespace ocp {
namespace {

constexpr int kKeepMagic = 0x534f4c4f;  // "SOLO" in IKEEP(1)
constexpr int kPrefix = 2;              // IW(1:2): NZ, where the factor starts in A

KktMatrix*& captureTarget() {
  thread_local KktMatrix* target = nullptr;
  return target;
}

constexpr int kNonFinite = -7, kNotStored = -8;  // our flags (MA27's are −6 … +3)

// MA27ID: MA27's defaults of ICNTL(1:3) (its output streams, its print level) and CNTL(1:3) (u = 0.1,
// the density switch, the zero-pivot bound); the rest 0 (ignored). Ipopt silences the streams and sets
// CNTL(1) to its ma27_pivtol before each factorisation.
void ma27id(ipfint* icntl, double* cntl) {
  std::fill(icntl, icntl + 30, 0);
  std::fill(cntl, cntl + 5, 0.0);
  icntl[0] = icntl[1] = 6;
  icntl[2] = 0;
  cntl[0] = 0.1;
  cntl[1] = 1.0;
  cntl[2] = 0.0;
}

// INFO(1:2) for an order or entry count out of range (MA27's −1 / −2), else false.
bool badSizes(const ipfint* n, const ipfint* nz, ipfint* info) {
  if (*n < 1) return info[0] = -1, info[1] = *n, true;
  if (*nz < 0) return info[0] = -2, info[1] = *nz, true;
  return false;
}

void ma27ad(ipfint* n, ipfint* nz, const ipfint* irn, const ipfint* icn, ipfint* /*iw*/, ipfint* /*liw*/, ipfint* ikeep,
            ipfint* /*iw1*/, ipfint* nsteps, ipfint* /*iflag*/, ipfint* /*icntl*/, double* /*cntl*/, ipfint* info,
            double* ops) {
  std::fill(info, info + 20, 0);
  if (badSizes(n, nz, info)) return;
  long outside = 0;  // entries with an index out of range
  for (long t = 0; t < *nz; ++t) outside += irn[t] < 1 || irn[t] > *n || icn[t] < 1 || icn[t] > *n;
  if (outside > 0) {  // Ipopt: "index of a matrix is out of range"
    info[0] = 1;
    info[1] = static_cast<int>(std::min<long>(outside, 0x7fffffff));
    return;
  }
  try {
    const auto p = ldlt::patternOf(*n, *nz, irn, icn, 1);
    ikeep[0] = kKeepMagic;
    ikeep[1] = static_cast<int>(p->serial & 0x7fffffff);
    ikeep[2] = static_cast<int>(p->serial >> 31);
    if (*n >= 2) ikeep[3] = ikeep[4] = 0;  // the analysis the solve's factorisations keep (none yet)
    // The size: that of the pattern's analysis used last on this thread, else an estimate. The analysis
    // itself waits for the values, which pair the weak diagonals (the first factorisation asks for more
    // room if the factor needs it: IFLAG −3 / −4).
    const auto s = ldlt::latestAnalysis(p);
    const long reals = s ? s->reals : 4 * *nz, ints = s ? s->ints : 8L * *n + reals;
    *nsteps = s ? s->nodes : 1;
    info[4] = static_cast<int>(std::min<long>(*nz + reals, 0x7fffffff));
    info[5] = static_cast<int>(std::min<long>(kPrefix + ints, 0x7fffffff));
    *ops = static_cast<double>(reals);
  } catch (...) {
    info[0] = kNotStored;
  }
}

std::shared_ptr<const ldlt::Pattern> patternOf(const ipfint* ikeep, int n, long nz, const ipfint* irn,
                                               const ipfint* icn) {
  if (ikeep[0] == kKeepMagic) {
    const long serial = static_cast<long>(ikeep[1]) | (static_cast<long>(ikeep[2]) << 31);
    if (auto p = ldlt::cachedPattern(serial); p && p->n == n && p->nz == nz) return p;
  }
  return ldlt::patternOf(n, nz, irn, icn, 1);  // (evicted, or analysed on another thread)
}

void ma27bd(ipfint* n, ipfint* nz, const ipfint* irn, const ipfint* icn, double* a, ipfint* la, ipfint* iw, ipfint* liw,
            ipfint* ikeep, ipfint* /*nsteps*/, ipfint* maxfrt, ipfint* /*iw1*/, ipfint* /*icntl*/, double* cntl,
            ipfint* info) {
  std::fill(info, info + 20, 0);
  if (badSizes(n, nz, info)) return;
  try {
    const auto p = patternOf(ikeep, *n, *nz, irn, icn);
    const double u = std::clamp(cntl[0], 1e-12, 0.5);
    if (KktMatrix*& into = captureTarget(); into) {
      into->n = *n;
      into->rows.assign(irn, irn + *nz);
      into->cols.assign(icn, icn + *nz);
      for (int& i : into->rows) --i;
      for (int& j : into->cols) --j;
      into->values.assign(a, a + *nz);
      into = nullptr;
    }
    iw[0] = *nz;
    iw[1] = 0;
    const bool keeps = *n >= 2 && ikeep[0] == kKeepMagic;  // (IKEEP has 3 N entries)
    long last = keeps ? static_cast<long>(ikeep[3]) | (static_cast<long>(ikeep[4]) << 31) : 0;
    const ldlt::Result r = ldlt::factorize(p, a, u, a + *nz, static_cast<long>(*la) - *nz, iw + kPrefix,
                                           static_cast<long>(*liw) - kPrefix, keeps ? &last : nullptr);
    if (keeps) ikeep[3] = static_cast<int>(last & 0x7fffffff), ikeep[4] = static_cast<int>(last >> 31);
    if (r.nonFinite >= 0) {  // Ipopt: a fatal error of the linear solver, the solve ends
      info[0] = kNonFinite;
      info[1] = static_cast<int>(std::min<long>(r.nonFinite + 1, 0x7fffffff));
      return;
    }
    if (!r.stored) {
      const bool ints = kPrefix + r.ints > *liw;
      const long need = ints ? kPrefix + r.ints : *nz + r.reals;
      // (a need beyond an int: Ipopt's meminc_factor × INFO(2) would overflow)
      info[0] = need > 0x7fffffff / 16 ? kNotStored : ints ? -3 : -4;
      info[1] = static_cast<int>(std::min<long>(need, 0x7fffffff));
      return;
    }
    *maxfrt = std::max(r.maxFront, 1);
    info[8] = static_cast<int>(std::min<long>(r.reals, 0x7fffffff));
    info[9] = static_cast<int>(std::min<long>(r.ints, 0x7fffffff));
    info[14] = r.negative;
    if (r.zero > 0) {
      info[0] = 3;
      info[1] = *n - r.zero;
    }
  } catch (...) {
    info[0] = kNotStored;
  }
}

void ma27cd(ipfint* /*n*/, double* a, ipfint* /*la*/, ipfint* iw, ipfint* /*liw*/, double* w, ipfint* /*maxfrt*/,
            double* rhs, ipfint* /*iw1*/, ipfint* /*nsteps*/, ipfint* /*icntl*/, double* /*cntl*/) {
  ldlt::solve(a + iw[0], iw + kPrefix, rhs, w);  // (no factor: nothing to do; MA27CD reports nothing)
}

}  // namespace

void captureNextIpoptKkt(KktMatrix* into) { captureTarget() = into; }

void registerIpoptLinearSolver() {
  static std::once_flag once;
  std::call_once(once, [] { LSL_setMA27(&ma27ad, &ma27bd, &ma27cd, &ma27id); });
}

}  // namespace ocp
