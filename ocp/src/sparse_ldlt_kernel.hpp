#pragma once
// The multifrontal LDLᵀ on caller-owned storage (internal): SparseLdlt and Ipopt's MA27 slot share it.
#include <cstdint>
#include <memory>
#include <vector>

namespace ocp::ldlt {

/// A matrix pattern: triplets (0-based) and the symmetric adjacency without the diagonal.
struct Pattern {
  int n = 0;
  long nz = 0;
  std::vector<int> entryRow, entryCol;  // per triplet
  std::vector<int> ap, ai;              // adjacency, column-compressed, sorted, no duplicates
  std::vector<int> aiEntry;             // per adjacency slot: a triplet holding that entry
  std::vector<int> byDegree;            // the rows by increasing degree (then index)
  std::vector<int> diagonalEntries, offDiagonalEntries;  // the triplets on and off the diagonal
  std::uint64_t hash = 0;
  long serial = 0;  // unique per pattern object in the process
};

/// The immutable analysis of a pattern with a pairing of its zero-diagonal rows: the assembly tree of
/// fronts in postorder.
struct Symbolic {
  std::shared_ptr<const Pattern> pattern;
  std::uint64_t pairing = 0;         // hash of the pairing it was built for
  std::vector<int> partner;          // the pairing: each paired row's partner, −1 if unpaired
  std::vector<int> nodeOf;           // per column: the node (front) that eliminates it without delays
  long serial = 0;                   // unique per analysis object in the process
  int nodes = 0;
  std::vector<int> colStart, cols;   // per node: the columns it eliminates (original indices)
  std::vector<int> rowStart, rows;   // per node: the rows below them (original indices), ancestors' columns
  std::vector<int> parent;           // node index, -1 at a root
  std::vector<int> children;         // per node: the number of children
  std::vector<int> entryStart;       // per node: its entries of A, as triplet indices
  std::vector<int> entry;
  // The fronts' layout without delayed pivots (a node's columns, then its rows), used by a factorisation
  // while no pivot is delayed: where each entry lands in its node's front, and where the rows of each
  // node's contribution block land in its parent's front.
  std::vector<int> entryOffset;      // per entry slot: i + j·f in its node's front (i ≥ j)
  std::vector<int> relative;         // per row slot: its position in the parent's front
  long reals = 0, ints = 0;          // storage of the factor without delayed pivots
  int maxFront = 0;
};

/// The pattern of triplets in `base`-based indices (1: Ipopt's Fortran convention), from this thread's
/// cache of patterns (32 MB, the least recently used evicted). Throws std::invalid_argument naming the
/// first index out of range.
std::shared_ptr<const Pattern> patternOf(int n, long nz, const int* irn, const int* jcn, int base);
/// The pattern with this serial number if this thread's cache still holds it, else null.
std::shared_ptr<const Pattern> cachedPattern(long serial);

/// The analysis of this pattern (any pairing) this thread used last, or null if none is cached.
std::shared_ptr<const Symbolic> latestAnalysis(const std::shared_ptr<const Pattern>& p);

struct Result {
  int negative = 0;   // negative eigenvalues (the inertia of D)
  int zero = 0;       // zero pivots: n − rank
  int delayed = 0;    // columns delayed to a parent front
  int maxFront = 0;   // the largest front, delays included (the solve's workspace)
  int fronts = 0;
  long reals = 0, ints = 0;  // the storage this factor needs
  bool stored = false;       // false: `reals`/`ints` exceeded the space given, nothing usable stored
  long nonFinite = -1;       // the first triplet with a non-finite value (then nothing is factorised)
};

/// Factorises A (values per triplet) into factor[0, lreals) and ifactor[0, lints), pivot threshold u.
/// The order pairs each weak diagonal with its largest neighbour (a 2×2 pivot candidate inside one
/// front); the analysis for a pattern and pairing is computed once per thread and cached. `last`
/// (optional, in/out: the serial of the analysis the previous factorisation of a sequence used, 0 for
/// none): that analysis is kept while its pairing still holds (every weak diagonal paired, with at
/// least 1e-3 of its row's largest off-diagonal entry), so a sequence of factorisations whose values drift
/// (an Ipopt solve) is not re-analysed for every new largest neighbour.
Result factorize(const std::shared_ptr<const Pattern>& p, const double* values, double u, double* factor, long lreals,
                 int* ifactor, long lints, long* last = nullptr);

/// Solves A x = b in place with a stored factor; work holds maxFront reals. False (x untouched) if
/// `ifactor` holds no factor.
bool solve(const double* factor, const int* ifactor, double* rhs, double* work);

}  // namespace ocp::ldlt
