// Multifrontal LDLᵀ with threshold 1×1 / 2×2 pivoting and delayed pivots (Duff & Reid's scheme, written
// from the textbook algorithm): analysis (AMD, elimination tree, supernodes), numeric factorisation of
// dense fronts, solve.
#include "ocp/sparse_ldlt.hpp"

#include <amd.h>

#include <Eigen/Core>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include "sparse_ldlt_kernel.hpp"

namespace ocp::ldlt {
namespace {

constexpr int kMagic = 0x4c444c54;  // "LDLT": marks a factor written by us
constexpr int kHeader = 4;          // magic, n, nodes, zero pivots; then one offset per node
constexpr int kNodeHeader = 4;      // f, k, offset (low, high 31 bits); then f indices, k pivot codes
constexpr double kZero = 1e-14;            // a pivot below kZero × its row's largest entry of A is zero
// A kept pairing's pair (i, j) with a weak diagonal i still holds while |a_ij| ≥ kPairKept max_k |a_ik|:
// its 2×2 pivot [a_ii a_ij; a_ij a_jj] is then far from singular (the front's threshold test decides).
constexpr double kPairKept = 1e-3;

std::uint64_t mix(std::uint64_t h, std::uint64_t v) {
  h ^= v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
  return h;
}

std::uint64_t patternHash(int n, long nz, const int* irn, const int* jcn) {
  std::uint64_t h = mix(static_cast<std::uint64_t>(n), static_cast<std::uint64_t>(nz));
  for (long t = 0; t < nz; ++t) h = mix(h, (static_cast<std::uint64_t>(irn[t]) << 32) ^ static_cast<unsigned>(jcn[t]));
  return h;
}

}  // namespace

namespace {

template <class V>
long bytesOfVector(const V& v) {
  return static_cast<long>(v.capacity() * sizeof(typename V::value_type));
}
long bytesOf(const Pattern& p) {
  return sizeof(p) + bytesOfVector(p.entryRow) + bytesOfVector(p.entryCol) + bytesOfVector(p.ap) + bytesOfVector(p.ai) +
         bytesOfVector(p.aiEntry) + bytesOfVector(p.byDegree) + bytesOfVector(p.diagonalEntries) +
         bytesOfVector(p.offDiagonalEntries);
}
long bytesOf(const Symbolic& s) {
  long b = sizeof(s);
  for (const auto* v : {&s.partner, &s.nodeOf, &s.colStart, &s.cols, &s.rowStart, &s.rows, &s.parent, &s.children, &s.entryStart,
                        &s.relative}) {
    b += bytesOfVector(*v);
  }
  return b + bytesOfVector(s.entry) + bytesOfVector(s.entryOffset);
}

// A small LRU cache per thread (the MPC repeats a handful of patterns), bounded in bytes.
template <class T>
class ThreadCache {
 public:
  explicit ThreadCache(long budget) : budget_(budget) {}
  template <class Match>
  std::shared_ptr<const T> find(Match match) {
    for (Entry& e : entries_) {
      if (match(*e.value)) return e.lastUse = ++clock_, e.value;
    }
    return nullptr;
  }
  template <class Match>
  std::shared_ptr<const T> findLatest(Match match) {  // of the matches, the one used last
    Entry* latest = nullptr;
    for (Entry& e : entries_) {
      if (match(*e.value) && (!latest || e.lastUse > latest->lastUse)) latest = &e;
    }
    return latest ? latest->value : nullptr;
  }
  void clear() { entries_.clear(), bytes_ = 0; }
  void insert(std::shared_ptr<const T> v) {
    const long b = bytesOf(*v);
    while (!entries_.empty() && (entries_.size() >= kMaxEntries || bytes_ + b > budget_)) {
      const auto lru = std::min_element(entries_.begin(), entries_.end(),
                                        [](const Entry& x, const Entry& y) { return x.lastUse < y.lastUse; });
      bytes_ -= lru->bytes;
      entries_.erase(lru);
    }
    entries_.push_back({std::move(v), ++clock_, b});
    bytes_ += b;
  }

 private:
  static constexpr std::size_t kMaxEntries = 256;  // (a lookup scans them all)
  struct Entry {
    std::shared_ptr<const T> value;
    long lastUse, bytes;
  };
  std::vector<Entry> entries_;
  long clock_ = 0, bytes_ = 0;
  const long budget_;
};

// The footstep MPC's KKT matrices take 12 patterns over a gait cycle, which cold starts' iterates pair
// 2–4 ways each: 34 analyses of 150 kB in the first cycle of cold updates (45 while Ipopt's analysis call
// added each pattern's plain one). With room for 32 analyses the least recently used was always the next
// one needed and AMD ran again on most cold updates (10 % of their time); 32 MB hold about 210 of them,
// or 9 of a 500-node offline plan's (3.3 MB each, its patterns 4.5 MB).
thread_local ThreadCache<Pattern> patterns(32L << 20);
thread_local ThreadCache<Symbolic> analyses(32L << 20);
thread_local long analysisCount = 0;
thread_local long factorisationCount = 0;

std::shared_ptr<const Pattern> buildPattern(int n, long nz, const int* irn, const int* jcn, int base, std::uint64_t hash) {
  if (n <= 0) throw std::invalid_argument("sparse LDLT: order n = " + std::to_string(n) + " must be positive");
  if (nz < 0) throw std::invalid_argument("sparse LDLT: " + std::to_string(nz) + " entries");
  for (long t = 0; t < nz; ++t) {
    if (irn[t] - base < 0 || irn[t] - base >= n || jcn[t] - base < 0 || jcn[t] - base >= n) {
      throw std::invalid_argument("sparse LDLT: entry " + std::to_string(t) + " at (" + std::to_string(irn[t]) + ", " +
                                  std::to_string(jcn[t]) + ") is outside the order " + std::to_string(n));
    }
  }
  static std::atomic<long> serials{0};
  auto p = std::make_shared<Pattern>();
  p->serial = ++serials;
  p->n = n;
  p->nz = nz;
  p->hash = hash;
  p->entryRow.resize(nz), p->entryCol.resize(nz);
  p->offDiagonalEntries.reserve(nz);
  for (long t = 0; t < nz; ++t) {
    p->entryRow[t] = irn[t] - base, p->entryCol[t] = jcn[t] - base;
    (irn[t] == jcn[t] ? p->diagonalEntries : p->offDiagonalEntries).push_back(static_cast<int>(t));
  }
  // the symmetric adjacency without the diagonal, sorted, no duplicates
  std::vector<int>& ap = p->ap;
  std::vector<int>& ai = p->ai;
  ap.assign(n + 1, 0);
  std::vector<int> deg(n, 0);
  for (int t : p->offDiagonalEntries) ++deg[p->entryRow[t]], ++deg[p->entryCol[t]];
  for (int j = 0; j < n; ++j) ap[j + 1] = ap[j] + deg[j];
  ai.resize(ap[n]);
  std::vector<int>& entryOf = p->aiEntry;
  entryOf.resize(ap[n]);
  std::vector<int> next(ap.begin(), ap.end() - 1);
  for (int t : p->offDiagonalEntries) {
    const int i = p->entryRow[t], j = p->entryCol[t];
    entryOf[next[j]] = t, ai[next[j]++] = i, entryOf[next[i]] = t, ai[next[i]++] = j;
  }
  int w = 0;  // (each column sorted and compacted in place: w never passes its start)
  std::vector<std::pair<int, int>> column;
  for (int j = 0; j < n; ++j) {
    const int begin = ap[j], end = ap[j + 1];
    column.clear();
    for (int q = begin; q < end; ++q) column.push_back({ai[q], entryOf[q]});
    std::sort(column.begin(), column.end());
    ap[j] = w;
    for (size_t q = 0; q < column.size(); ++q) {
      if (q == 0 || column[q].first != column[q - 1].first) ai[w] = column[q].first, entryOf[w++] = column[q].second;
    }
  }
  ap[n] = w;
  ai.resize(w);
  p->aiEntry.resize(w);
  p->byDegree.resize(n);
  for (int i = 0; i < n; ++i) p->byDegree[i] = i;
  std::stable_sort(p->byDegree.begin(), p->byDegree.end(), [&](int a, int b) { return ap[a + 1] - ap[a] < ap[b + 1] - ap[b]; });
  return p;
}

std::uint64_t pairingHash(const std::vector<int>& partner, int n) {
  std::uint64_t h = 1469598103934665603ULL;
  for (int i = 0; i < n; ++i) {
    if (partner[i] > i) h = mix(h, (static_cast<std::uint64_t>(i) << 32) | static_cast<unsigned>(partner[i]));
  }
  return h;
}

// Ordering: AMD on the graph with each pair (i, partner[i]) one vertex, expanded with the pair's members
// consecutive.
std::vector<int> ordering(const Pattern& P, const std::vector<int>& partner) {
  const int n = P.n;
  const std::vector<int>& ap = P.ap;
  const std::vector<int>& ai = P.ai;
  std::vector<int> order(n);
  {
    std::vector<int> vertexOf(n), first(n, -1), second(n, -1);  // compressed vertex → its members
    int nv = 0;
    for (int i = 0; i < n; ++i) {
      if (partner[i] >= 0 && partner[i] < i) continue;  // (with its partner)
      vertexOf[i] = nv, first[nv] = i;
      if (partner[i] > i) vertexOf[partner[i]] = nv, second[nv] = partner[i];
      ++nv;
    }
    std::vector<int> cp(nv + 1, 0), ci, mark(nv, -1);
    for (int v = 0; v < nv; ++v) {
      for (int member : {first[v], second[v]}) {
        if (member < 0) continue;
        for (int q = ap[member]; q < ap[member + 1]; ++q) {
          const int u = vertexOf[ai[q]];
          if (u != v && mark[u] != v) mark[u] = v, ci.push_back(u);
        }
      }
      cp[v + 1] = static_cast<int>(ci.size());
    }
    std::vector<int> corder(nv);
    if (ci.empty()) {
      for (int v = 0; v < nv; ++v) corder[v] = v;  // diagonal: any order
    } else if (amd_order(nv, cp.data(), ci.data(), corder.data(), nullptr, nullptr) < 0) {
      throw std::runtime_error("sparse LDLT: AMD ordering failed");
    }
    int k = 0;
    for (int v : corder) {
      order[k++] = first[v];
      if (second[v] >= 0) order[k++] = second[v];
    }
  }
  return order;
}

// The elimination order in postorder: var[k] the variable eliminated k-th, colPos its inverse, par the
// elimination tree over those positions (−1 at a root).
struct Tree {
  std::vector<int> var, colPos, par;
};

// Tree: the elimination tree of the order (Liu's algorithm), then its postorder, a pair's first member
// kept just before its partner (its parent).
Tree tree(const Pattern& P, const std::vector<int>& partner, const std::vector<int>& order) {
  const int n = P.n;
  const std::vector<int>& ap = P.ap;
  const std::vector<int>& ai = P.ai;
  std::vector<int> pos(n);
  for (int k = 0; k < n; ++k) pos[order[k]] = k;
  std::vector<int> parent(n, -1), ancestor(n, -1);
  for (int k = 0; k < n; ++k) {
    const int j = order[k];
    for (int q = ap[j]; q < ap[j + 1]; ++q) {
      for (int r = pos[ai[q]]; r != -1 && r < k;) {
        const int up = ancestor[r];
        ancestor[r] = k;
        if (up == -1) parent[r] = k;
        r = up;
      }
    }
  }
  // Postorder of the tree: the final elimination order.
  std::vector<int> post;
  {
    std::vector<int> head(n, -1), nextSibling(n, -1), stack;
    // children in increasing order, except a pair's first member, visited last: it stays just
    // before its partner (its parent)
    for (int k = n - 1; k >= 0; --k) {
      if (parent[k] == -1 || (partner[order[k]] >= 0 && pos[partner[order[k]]] == parent[k])) continue;
      nextSibling[k] = head[parent[k]], head[parent[k]] = k;
    }
    for (int k = 0; k < n; ++k) {
      if (parent[k] == -1 || !(partner[order[k]] >= 0 && pos[partner[order[k]]] == parent[k])) continue;
      int* link = &head[parent[k]];
      while (*link != -1) link = &nextSibling[*link];
      *link = k;
    }
    post.reserve(n);
    for (int root = 0; root < n; ++root) {
      if (parent[root] != -1) continue;
      stack.push_back(root);
      while (!stack.empty()) {
        const int top = stack.back();
        if (head[top] != -1) {
          const int child = head[top];
          head[top] = nextSibling[child];
          stack.push_back(child);
        } else {
          post.push_back(top);
          stack.pop_back();
        }
      }
    }
  }
  std::vector<int> rank(n);  // AMD position → postorder position
  for (int k = 0; k < n; ++k) rank[post[k]] = k;
  Tree t{std::vector<int>(n), std::vector<int>(n), std::vector<int>(n)};
  std::vector<int>& var = t.var;
  std::vector<int>& colPos = t.colPos;
  std::vector<int>& par = t.par;
  for (int k = 0; k < n; ++k) var[k] = order[post[k]];
  for (int k = 0; k < n; ++k) colPos[var[k]] = k;
  for (int k = 0; k < n; ++k) par[k] = parent[post[k]] == -1 ? -1 : rank[parent[post[k]]];
  return t;
}

// Per postorder column the size of its structure below the diagonal (count), the sorted structures of
// the fundamental supernodes' last columns (saved, from savedStart), the fundamental supernodes.
struct Supernodes {
  std::vector<int> count, savedStart, saved, snodeOf, snodeFirst, snodeLast;
};

// Supernodes: the column structures and the fundamental supernodes of the tree.
Supernodes supernodes(const Pattern& P, const std::vector<int>& partner, const Tree& t) {
  const int n = P.n;
  const std::vector<int>& ap = P.ap;
  const std::vector<int>& ai = P.ai;
  const std::vector<int>& var = t.var;
  const std::vector<int>& colPos = t.colPos;
  const std::vector<int>& par = t.par;
  Supernodes sn;
  // Column structures below the diagonal (postorder positions): A's column merged with the children's.
  // In postorder a column's children are the last structures on a stack; each is merged into its parent
  // and dropped, except (sorted) those of the last columns of fundamental supernodes, the nodes' rows.
  std::vector<int>& count = sn.count;
  count.assign(n, 0);
  std::vector<int> childCount(n, 0);
  for (int k = 0; k < n; ++k) {
    if (par[k] != -1) ++childCount[par[k]];
  }
  // Fundamental supernodes: k + 1 continues k's when k is its only child and the structures nest, or
  // when k and k + 1 are a pair (one front for a pair).
  auto continues = [&](int k, int next) {
    return next == k + 1 && par[k] == next &&
           (partner[var[k]] == var[next] || (childCount[next] == 1 && count[k] == count[next] + 1));
  };
  std::vector<int>& savedStart = sn.savedStart;  // per supernode's last column: its structure, sorted
  std::vector<int>& saved = sn.saved;
  savedStart.assign(n, -1);
  {
    // the stack: per open column (its parent not yet reached) its index, then its structure, which
    // begins at stackStart[c] for the c-th of them
    std::vector<int> mark(n, -1), stack, stackStart, built;
    auto structureEnd = [&](int c) {
      return c + 1 < static_cast<int>(stackStart.size()) ? stackStart[c + 1] - 1 : static_cast<int>(stack.size());
    };
    auto save = [&](const int* st, int size, int k) {
      savedStart[k] = static_cast<int>(saved.size());
      saved.insert(saved.end(), st, st + size);
      std::sort(saved.end() - size, saved.end());
    };
    for (int k = 0; k < n; ++k) {
      built.clear();
      mark[k] = k;
      const int j = var[k];
      for (int q = ap[j]; q < ap[j + 1]; ++q) {
        const int r = colPos[ai[q]];
        if (r > k && mark[r] != k) mark[r] = k, built.push_back(r);
      }
      const int firstChild = static_cast<int>(stackStart.size()) - childCount[k];
      for (int c = firstChild; c < static_cast<int>(stackStart.size()); ++c) {
        for (int q = stackStart[c]; q < structureEnd(c); ++q) {
          const int r = stack[q];
          if (mark[r] != k) mark[r] = k, built.push_back(r);
        }
      }
      count[k] = static_cast<int>(built.size());
      for (int c = firstChild; c < static_cast<int>(stackStart.size()); ++c) {  // the children, merged
        const int col = stack[stackStart[c] - 1];
        if (!continues(col, k)) save(&stack[stackStart[c]], structureEnd(c) - stackStart[c], col);
      }
      if (firstChild < static_cast<int>(stackStart.size())) {
        stack.resize(stackStart[firstChild] - 1);
        stackStart.resize(firstChild);
      }
      if (par[k] == -1) {
        save(built.data(), count[k], k);
      } else {
        stack.push_back(k);
        stackStart.push_back(static_cast<int>(stack.size()));
        stack.insert(stack.end(), built.begin(), built.end());
      }
    }
  }

  std::vector<int>& snodeOf = sn.snodeOf;
  std::vector<int>& snodeFirst = sn.snodeFirst;
  std::vector<int>& snodeLast = sn.snodeLast;
  snodeOf.assign(n, 0);
  for (int k = 0; k < n; ++k) {
    if (k > 0 && continues(k - 1, k)) {
      snodeOf[k] = snodeOf[k - 1];
      snodeLast.back() = k;
    } else {
      snodeOf[k] = static_cast<int>(snodeFirst.size());
      snodeFirst.push_back(k);
      snodeLast.push_back(k);
    }
  }
  return sn;
}

// Amalgamation: the supernodes merged into the nodes (fronts) of s, their tree, columns and rows;
// returns per postorder column its node.
std::vector<int> amalgamate(Symbolic* s, const Tree& t, const Supernodes& sn) {
  const int n = static_cast<int>(t.var.size());
  const std::vector<int>& var = t.var;
  const std::vector<int>& par = t.par;
  const std::vector<int>& count = sn.count;
  const std::vector<int>& snodeOf = sn.snodeOf;
  const std::vector<int>& snodeFirst = sn.snodeFirst;
  const std::vector<int>& snodeLast = sn.snodeLast;
  const int ns = static_cast<int>(snodeFirst.size());
  // Relaxed amalgamation (after CHOLMOD's rule): a child merges into its parent when the merged front
  // stays small or adds few explicit zeros. The thresholds: fastest on the footstep MPC's KKT system,
  // where fronts cost as much in data movement as in arithmetic (fewer merges: less arithmetic, more
  // fronts). Columns of a node need not be contiguous.
  std::vector<int> sParent(ns, -1), sCols(ns), sRows(ns), into(ns);
  std::vector<long> sTrue(ns);  // true nonzeros of L in the node (its dense trapezoid when fundamental)
  for (int q = 0; q < ns; ++q) {
    const int last = snodeLast[q];
    sParent[q] = par[last] == -1 ? -1 : snodeOf[par[last]];
    sCols[q] = last - snodeFirst[q] + 1;
    sRows[q] = count[last];
    const long c = sCols[q];
    sTrue[q] = c * (c + 1) / 2 + c * sRows[q];
    into[q] = q;
  }
  auto findRoot = [&](int q) {
    while (into[q] != q) q = into[q] = into[into[q]];
    return q;
  };
  for (int q = 0; q < ns; ++q) {  // children precede parents (postorder)
    const int p = sParent[q];
    if (p == -1) continue;
    const long nc = sCols[q] + sCols[p], nr = sRows[p];
    const long stored = nc * (nc + 1) / 2 + nc * nr;
    const double zeros = static_cast<double>(stored - sTrue[q] - sTrue[p]) / static_cast<double>(stored);
    const bool merge = nc <= 4 || (nc <= 16 && zeros < 0.4) || zeros < 0.02;
    if (!merge) continue;
    into[q] = p;
    sCols[p] = static_cast<int>(nc);
    sTrue[p] += sTrue[q];
  }
  // Nodes: the surviving supernodes, in the order of their last column (a postorder of the node tree).
  std::vector<int> nodeOf(ns, -1);
  int nodes = 0;
  for (int q = 0; q < ns; ++q) {
    if (into[q] == q) nodeOf[q] = nodes++;
  }
  s->nodes = nodes;
  s->parent.assign(nodes, -1);
  s->children.assign(nodes, 0);
  std::vector<int> colNode(n);
  for (int k = 0; k < n; ++k) colNode[k] = nodeOf[findRoot(snodeOf[k])];
  s->nodeOf.resize(n);
  for (int k = 0; k < n; ++k) s->nodeOf[var[k]] = colNode[k];
  std::vector<int> nodeLast(nodes);
  for (int q = 0; q < ns; ++q) {
    if (into[q] != q) continue;
    const int v = nodeOf[q];
    nodeLast[v] = snodeLast[q];
    const int p = sParent[q];
    s->parent[v] = p == -1 ? -1 : nodeOf[findRoot(p)];
    if (s->parent[v] != -1) ++s->children[s->parent[v]];
  }
  // Columns per node (postorder positions ascending), rows: the last column's structure.
  s->colStart.assign(nodes + 1, 0);
  for (int k = 0; k < n; ++k) ++s->colStart[colNode[k] + 1];
  for (int v = 0; v < nodes; ++v) s->colStart[v + 1] += s->colStart[v];
  s->cols.resize(n);
  {
    std::vector<int> next(s->colStart.begin(), s->colStart.end() - 1);
    for (int k = 0; k < n; ++k) s->cols[next[colNode[k]]++] = var[k];
  }
  s->rowStart.assign(nodes + 1, 0);
  for (int v = 0; v < nodes; ++v) s->rowStart[v + 1] = s->rowStart[v] + count[nodeLast[v]];
  s->rows.resize(s->rowStart[nodes]);
  for (int v = 0; v < nodes; ++v) {
    const int* st = &sn.saved[sn.savedStart[nodeLast[v]]];
    for (int q = 0; q < count[nodeLast[v]]; ++q) s->rows[s->rowStart[v] + q] = var[st[q]];
  }
  return colNode;
}

// Assembly map: A's entries by node, where each lands in its node's front and where each node's rows land
// in its parent's (the layout without delays), and the factor's size without delays.
void assemblyMap(Symbolic* s, const std::vector<int>& colPos, const std::vector<int>& colNode) {
  const Pattern& P = *s->pattern;
  const int n = P.n, nodes = s->nodes;
  const long nz = P.nz;
  // Entries by node: the node of the earlier of their two columns.
  s->entryStart.assign(nodes + 1, 0);
  std::vector<int> entryNode(nz);
  for (long t = 0; t < nz; ++t) {
    entryNode[t] = colNode[std::min(colPos[P.entryRow[t]], colPos[P.entryCol[t]])];
    ++s->entryStart[entryNode[t] + 1];
  }
  for (int v = 0; v < nodes; ++v) s->entryStart[v + 1] += s->entryStart[v];
  s->entry.resize(nz);
  {
    std::vector<int> next(s->entryStart.begin(), s->entryStart.end() - 1);
    for (long t = 0; t < nz; ++t) s->entry[next[entryNode[t]]++] = static_cast<int>(t);
  }
  {  // the layout without delays (see Symbolic)
    std::vector<int> position(n, -1), childStart(nodes + 1, 0), child(nodes);
    for (int v = 0; v < nodes; ++v) childStart[v + 1] = childStart[v] + s->children[v];
    {
      std::vector<int> next(childStart.begin(), childStart.end() - 1);
      for (int v = 0; v < nodes; ++v) {
        if (s->parent[v] >= 0) child[next[s->parent[v]]++] = v;
      }
    }
    s->entryOffset.resize(nz);
    s->relative.resize(s->rows.size());
    for (int v = 0; v < nodes; ++v) {
      int f = 0;
      for (int q = s->colStart[v]; q < s->colStart[v + 1]; ++q) position[s->cols[q]] = f++;
      for (int q = s->rowStart[v]; q < s->rowStart[v + 1]; ++q) position[s->rows[q]] = f++;
      if (f > 46340) {  // (f² positions in an int; such a front alone would take 17 GB)
        throw std::length_error("sparse LDLT: a front of " + std::to_string(f) + " rows, more than 46 340");
      }
      for (int e = s->entryStart[v]; e < s->entryStart[v + 1]; ++e) {
        const int a = position[P.entryRow[s->entry[e]]], b = position[P.entryCol[s->entry[e]]];
        s->entryOffset[e] = std::max(a, b) + std::min(a, b) * f;
      }
      for (int c = childStart[v]; c < childStart[v + 1]; ++c) {
        const int u = child[c];
        for (int q = s->rowStart[u]; q < s->rowStart[u + 1]; ++q) s->relative[q] = position[s->rows[q]];
      }
      for (int q = s->colStart[v]; q < s->colStart[v + 1]; ++q) position[s->cols[q]] = -1;
      for (int q = s->rowStart[v]; q < s->rowStart[v + 1]; ++q) position[s->rows[q]] = -1;
    }
  }
  s->reals = 0;
  s->ints = kHeader + nodes;
  for (int v = 0; v < nodes; ++v) {
    const long k = s->colStart[v + 1] - s->colStart[v], f = k + s->rowStart[v + 1] - s->rowStart[v];
    s->reals += f * k;
    s->ints += kNodeHeader + f + k;
    s->maxFront = std::max(s->maxFront, static_cast<int>(f));
  }
}

// The analysis of a pattern with a pairing: ordering, tree, supernodes, amalgamation, assembly map.
std::shared_ptr<const Symbolic> analyse(const std::shared_ptr<const Pattern>& pat, const std::vector<int>& partner,
                                        std::uint64_t pairing) {
  static std::atomic<long> serials{0};
  auto s = std::make_shared<Symbolic>();
  s->pattern = pat;
  s->pairing = pairing;
  s->partner = partner;
  s->serial = ++serials;
  const Tree t = tree(*pat, partner, ordering(*pat, partner));
  const std::vector<int> colNode = amalgamate(s.get(), t, supernodes(*pat, partner, t));
  assemblyMap(s.get(), t.colPos, colNode);
  return s;
}

}  // namespace

std::shared_ptr<const Pattern> patternOf(int n, long nz, const int* irn, const int* jcn, int base) {
  const std::uint64_t h = patternHash(n, nz, irn, jcn);
  auto found = patterns.find([&](const Pattern& p) {
    if (p.hash != h || p.n != n || p.nz != nz) return false;
    for (long t = 0; t < nz; ++t) {
      if (p.entryRow[t] != irn[t] - base || p.entryCol[t] != jcn[t] - base) return false;
    }
    return true;
  });
  if (found) return found;
  auto p = buildPattern(n, nz, irn, jcn, base, h);
  patterns.insert(p);
  return p;
}

std::shared_ptr<const Pattern> cachedPattern(long serial) {
  return patterns.find([&](const Pattern& p) { return p.serial == serial; });
}

namespace {
std::shared_ptr<const Symbolic> analysisFor(const std::shared_ptr<const Pattern>& p, const std::vector<int>& partner) {
  const std::uint64_t pairing = pairingHash(partner, p->n);
  auto found = analyses.find([&](const Symbolic& s) { return s.pattern == p && s.pairing == pairing; });
  if (found) return found;
  auto s = analyse(p, partner, pairing);
  ++analysisCount;
  analyses.insert(s);
  return s;
}
}  // namespace

std::shared_ptr<const Symbolic> latestAnalysis(const std::shared_ptr<const Pattern>& p) {
  return analyses.findLatest([&](const Symbolic& s) { return s.pattern == p; });
}

namespace {

/// The per-thread working memory of a factorisation: grows to the largest problem, never shrinks.
struct Workspace {
  std::vector<double> front, stackValues, scale, offDiagonalMax, diagonal, product;
  std::vector<int> map, stackIndices, index, pivot, partner, location;
  struct Block {
    long values, indices;
    int m, delayed, node;
  };
  std::vector<Block> stack;
};

template <class T>
void ensure(std::vector<T>& v, size_t n) {
  if (v.size() < n) v.resize(n);
}

// Swaps variables a < b of the symmetric front F (lower triangle, column-major, leading dimension f).
void symmetricSwap(double* F, int f, int a, int b, int* index) {
  if (a == b) return;
  auto at = [&](int i, int j) -> double& { return F[static_cast<long>(j) * f + i]; };
  std::swap(at(a, a), at(b, b));
  for (int i = 0; i < a; ++i) std::swap(at(a, i), at(b, i));
  for (int i = a + 1; i < b; ++i) std::swap(at(i, a), at(b, i));
  for (int i = b + 1; i < f; ++i) std::swap(at(i, a), at(i, b));
  std::swap(index[a], index[b]);
}

// Two doubles in a 128-bit register (GCC's vector extension: SSE2 on x86-64, NEON on aarch64), loaded
// and stored unaligned. No intrinsics: the same source builds on both, and |v| and max are exact, so
// the kernels round alike wherever the compiler does not fuse a multiply and an add (see docs/ipopt.md).
typedef double V2 __attribute__((vector_size(16)));
typedef std::uint64_t U2 __attribute__((vector_size(16)));
V2 load(const double* p) {
  V2 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
void store(double* p, V2 v) { std::memcpy(p, &v, sizeof v); }
// |v| (the sign bits cleared) and max(a, b) lane by lane, for finite entries
V2 abs2(V2 v) {
  U2 bits;
  std::memcpy(&bits, &v, sizeof v);
  bits &= U2{0x7fffffffffffffffULL, 0x7fffffffffffffffULL};
  std::memcpy(&v, &bits, sizeof v);
  return v;
}
V2 max2(V2 a, V2 b) { return a > b ? a : b; }

// C −= A Bᵀ on C's lower triangle (and, within the 4×4 blocks on its diagonal, a few entries above it,
// which no one reads): C m×m (leading dimension ldc), A and B m×k (A's leading dimension lda, B's m).
// Tiles of 4 rows × 4 columns of C accumulate in registers over k, so each loaded pair of A's entries
// serves four columns; the sums run over q in order, the same arithmetic on any machine.
void lowerUpdate(double* C, int ldc, const double* A, int lda, const double* B, int ldb, int m, int k) {
  int c0 = 0;
  for (; c0 + 4 <= m; c0 += 4) {
    int i = c0;
    for (; i + 4 <= m; i += 4) {
      V2 acc[4][2] = {};
      for (int q = 0; q < k; ++q) {
        const double* a = A + static_cast<long>(q) * lda + i;
        const V2 a0 = load(a), a1 = load(a + 2);
        const double* b = B + static_cast<long>(q) * ldb + c0;
        for (int j = 0; j < 4; ++j) {
          const V2 bj = {b[j], b[j]};
          acc[j][0] += a0 * bj, acc[j][1] += a1 * bj;
        }
      }
      for (int j = 0; j < 4; ++j) {
        double* c = C + static_cast<long>(c0 + j) * ldc + i;
        store(c, load(c) - acc[j][0]), store(c + 2, load(c + 2) - acc[j][1]);
      }
    }
    for (; i < m; ++i) {  // the last rows below the tiles
      double acc[4] = {};
      for (int q = 0; q < k; ++q) {
        const double ai = A[static_cast<long>(q) * lda + i];
        const double* b = B + static_cast<long>(q) * ldb + c0;
        for (int j = 0; j < 4; ++j) acc[j] += ai * b[j];
      }
      for (int j = 0; j < 4; ++j) C[static_cast<long>(c0 + j) * ldc + i] -= acc[j];
    }
  }
  for (int c = c0; c < m; ++c) {  // the last columns
    for (int i = c; i < m; ++i) {
      double acc = 0.0;
      for (int q = 0; q < k; ++q) acc += A[static_cast<long>(q) * lda + i] * B[static_cast<long>(q) * ldb + c];
      C[static_cast<long>(c) * ldc + i] -= acc;
    }
  }
}

// max_i |x_i| over n entries (0 for none), two lanes at a time.
double absMax(const double* x, int n) {
  V2 g = {0.0, 0.0};
  int i = 0;
  for (; i + 2 <= n; i += 2) {
    g = max2(g, abs2(load(x + i)));
  }
  double r = std::max(g[0], g[1]);
  for (; i < n; ++i) r = std::max(r, std::abs(x[i]));
  return r;
}

struct FrontResult {
  int eliminated = 0, negative = 0, zero = 0;
};

// Pivot: the partial factorisation of a front, eliminating pivots among the fully summed [0, nfs) (all
// of them at a root); the rows past nfs are scaled to L's, the block they span is left to
// updateContribution. Column p of F becomes L's (D on the diagonal; a 2×2 block's off-diagonal at
// (p + 1, p)). pivot[p]: 1 a 1×1, 2 / 3 the two of a 2×2, 0 a zero pivot.
FrontResult pivotFront(double* F, int f, int nfs, bool root, double u, int* index, int* pivot, const double* scale,
                       double* work) {
  auto at = [&](int i, int j) -> double& { return F[static_cast<long>(j) * f + i]; };
  FrontResult res;
  int p = 0;
  // the largest |entry| of column j over rows p.. other than j and (optionally) `skip`; the largest
  // fully summed one in `partner`
  auto columnMax = [&](int j, int skip, int* partner) {
    double g = 0.0, gfs = 0.0;
    for (int i = p; i < j; ++i) {
      if (i == skip) continue;
      const double v = std::abs(at(j, i));
      g = std::max(g, v);
      if (partner && v > gfs) gfs = v, *partner = i;
    }
    const int tail = std::max(j + 1, skip < nfs ? nfs : skip + 1);  // rows past the fully summed and `skip`
    for (int i = j + 1; i < tail; ++i) {
      if (i == skip) continue;
      const double v = std::abs(at(i, j));
      g = std::max(g, v);
      if (partner && i < nfs && v > gfs) gfs = v, *partner = i;
    }
    return std::max(g, absMax(&at(0, j) + tail, f - tail));
  };
  // Eliminates the 1×1 pivot q: scales column q to L's and updates the later fully summed columns by
  // it, the first of them in the same pass, whose largest |entry| below the diagonal it returns (−1 if
  // q + 1 is not fully summed). (The columns beyond nfs: one product at the end.)
  auto eliminate1 = [&](int q) {
    const double d = at(q, q), inv = 1.0 / d;
    double* l = &at(0, q);
    for (int c = q + 1; c < nfs; ++c) work[c] = l[c];  // column q's entries before scaling
    double next = -1.0;
    if (q + 1 == nfs) {
      for (int i = q + 1; i < f; ++i) l[i] *= inv;
    } else {
      const int c = q + 1;
      const double wc = work[c];
      double* col = &at(0, c);
      l[c] *= inv;
      col[c] -= wc * l[c];
      V2 g = {0.0, 0.0};
      const V2 w2 = {wc, wc}, inv2 = {inv, inv};
      int i = c + 1;
      for (; i + 2 <= f; i += 2) {
        const V2 li = load(l + i) * inv2, x = load(col + i) - w2 * li;
        store(l + i, li), store(col + i, x);
        g = max2(g, abs2(x));
      }
      next = std::max(g[0], g[1]);
      for (; i < f; ++i) l[i] *= inv, col[i] -= wc * l[i], next = std::max(next, std::abs(col[i]));
      for (int c2 = c + 1; c2 < nfs; ++c2) {
        const double w = work[c2];
        if (w == 0.0) continue;
        double* col2 = &at(0, c2);
        for (int r = c2; r < f; ++r) col2[r] -= w * l[r];
      }
    }
    pivot[q] = 1;
    if (d < 0.0) ++res.negative;
    return next;
  };
  auto eliminate2 = [&](int q) {
    const double a = at(q, q), b = at(q + 1, q), c = at(q + 1, q + 1), det = a * c - b * b, inv = 1.0 / det;
    const double* c0 = &at(0, q);
    const double* c1 = &at(0, q + 1);
    for (int col = q + 2; col < nfs; ++col) {
      const double x0 = at(col, q), x1 = at(col, q + 1);
      const double w0 = (c * x0 - b * x1) * inv, w1 = (a * x1 - b * x0) * inv;
      if (w0 == 0.0 && w1 == 0.0) continue;
      double* cc = &at(0, col);
      for (int i = col; i < f; ++i) cc[i] -= w0 * c0[i] + w1 * c1[i];
    }
    double* l0 = &at(0, q);
    double* l1 = &at(0, q + 1);
    for (int i = q + 2; i < f; ++i) {
      const double x0 = l0[i], x1 = l1[i];
      l0[i] = (c * x0 - b * x1) * inv;
      l1[i] = (a * x1 - b * x0) * inv;
    }
    pivot[q] = 2, pivot[q + 1] = 3;
    if (det < 0.0) {
      ++res.negative;
    } else if (a + c < 0.0) {
      res.negative += 2;
    }
  };
  // the 2×2 test: |P⁻¹| (γ_j, γ_r)ᵀ ≤ 1/u componentwise, γ the columns' largest other entries
  auto accept2 = [&](int j, int r, double uu) {
    const int lo = std::min(j, r), hi = std::max(j, r);
    const double a = at(j, j), b = at(hi, lo), c = at(r, r), det = a * c - b * b;
    const double tiny = kZero * std::max(scale[index[j]], scale[index[r]]);
    if (std::abs(b) <= tiny || std::abs(det) <= kZero * std::max(std::abs(a * c), b * b)) return false;
    const double gj = columnMax(j, r, nullptr), gr = columnMax(r, j, nullptr);
    return (std::abs(c) * gj + std::abs(b) * gr) * uu <= std::abs(det) &&
           (std::abs(b) * gj + std::abs(a) * gr) * uu <= std::abs(det);
  };
  auto place2 = [&](int j, int r) {  // moves j to p and r to p + 1
    symmetricSwap(F, f, p, j, index);
    if (r == p) r = j;
    symmetricSwap(F, f, p + 1, r, index);
  };
  double known = -1.0;  // column p's largest |entry| below the diagonal when the last elimination took it
  while (p < nfs) {
    bool done = false;
    for (int j = p; j < nfs && !done; ++j) {
      int partner = -1;
      const bool fused = j == p && known >= 0.0;
      const double g = fused ? known : columnMax(j, -1, &partner);
      const double d = std::abs(at(j, j));
      known = -1.0;
      if (d > kZero * scale[index[j]] && d >= u * g) {
        symmetricSwap(F, f, p, j, index);
        known = eliminate1(p);
        p += 1, done = true;
        continue;
      }
      if (fused) columnMax(j, -1, &partner);  // (its partner)
      if (partner >= 0 && accept2(j, partner, u)) {
        place2(j, partner);
        eliminate2(p);
        p += 2, done = true;
      }
    }
    if (done) continue;
    if (!root) break;  // the rest is delayed to the parent
    // A root must eliminate everything: the largest diagonal, else the best 2×2, else a zero pivot.
    int best = -1;
    double bestValue = 0.0;
    for (int j = p; j < nfs; ++j) {
      const double d = std::abs(at(j, j));
      if (d > kZero * scale[index[j]] && d > bestValue) bestValue = d, best = j;
    }
    if (best >= 0) {
      symmetricSwap(F, f, p, best, index);
      eliminate1(p);
      p += 1;
      continue;
    }
    int partner = -1;
    columnMax(p, -1, &partner);
    if (partner >= 0 && accept2(p, partner, 0.0)) {
      place2(p, partner);
      eliminate2(p);
      p += 2;
      continue;
    }
    // a zero pivot: its column is (numerically) zero; the solution's component is set to 0
    for (int i = p; i < f; ++i) at(i, p) = 0.0;
    for (int i = 0; i < p; ++i) at(p, i) = 0.0;
    pivot[p] = 0;
    ++res.zero;
    p += 1;
  }
  res.eliminated = p;
  return res;
}

// Update: the contribution block F[nfs:, nfs:] −= L₂₁ D L₂₁ᵀ of the k pivots eliminated,
// L₂₁ = L[nfs:, :k], as one tiled product (work: room for L₂₁ D).
void updateContribution(double* F, int f, int nfs, int k, const int* pivot, double* work) {
  auto at = [&](int i, int j) -> double& { return F[static_cast<long>(j) * f + i]; };
  const int m = f - nfs;
  if (m > 0 && k > 0) {
    using Block = Eigen::Map<Eigen::MatrixXd, 0, Eigen::OuterStride<>>;
    const Block l21(F + nfs, m, k, Eigen::OuterStride<>(f));
    Eigen::Map<Eigen::MatrixXd> wd(work, m, k);  // L₂₁ D
    for (int q = 0; q < k;) {
      if (pivot[q] == 2) {
        const double a = at(q, q), b = at(q + 1, q), c = at(q + 1, q + 1);
        wd.col(q) = a * l21.col(q) + b * l21.col(q + 1);
        wd.col(q + 1) = b * l21.col(q) + c * l21.col(q + 1);
        q += 2;
      } else {
        wd.col(q) = at(q, q) * l21.col(q);  // (0 for a zero pivot: its column is 0)
        q += 1;
      }
    }
    lowerUpdate(F + static_cast<long>(nfs) * f + nfs, f, F + nfs, f, work, m, m, k);
  }
}

// Assemble: the front of node v, f × f (lower triangle, column-major) in F, its variables in w.index
// (the node's columns, the columns its children delayed, its rows): A's entries and the children's
// contribution blocks (extend-add), at the analysis' precomputed positions while no pivot is delayed
// (ndel = 0), else through a map of the variables.
void assembleFront(const Symbolic& s, int v, const double* values, Workspace& w, size_t firstChild, int ndel, double* F,
                   int f) {
  const Pattern& P = *s.pattern;
  for (int c = 0; c < f; ++c) std::fill(F + static_cast<long>(c) * f + c, F + static_cast<long>(c + 1) * f, 0.0);
  int* index = w.index.data();
  int l = 0;
  for (int q = s.colStart[v]; q < s.colStart[v + 1]; ++q) index[l++] = s.cols[q];
  for (size_t c = firstChild; c < w.stack.size(); ++c) {
    for (int q = 0; q < w.stack[c].delayed; ++q) index[l++] = w.stackIndices[w.stack[c].indices + q];
  }
  for (int q = s.rowStart[v]; q < s.rowStart[v + 1]; ++q) index[l++] = s.rows[q];
  auto at = [&](int i, int j) -> double& { return F[static_cast<long>(j) * f + i]; };
  if (ndel == 0) {  // the analysis' layout: its precomputed positions
    for (int e = s.entryStart[v]; e < s.entryStart[v + 1]; ++e) F[s.entryOffset[e]] += values[s.entry[e]];
    for (size_t c = firstChild; c < w.stack.size(); ++c) {
      const Workspace::Block& blk = w.stack[c];
      const int m = blk.m;
      const double* cv = &w.stackValues[blk.values];
      const int* rel = &s.relative[s.rowStart[blk.node]];
      for (int a = 0; a < m; ++a) {
        const double* src = cv + static_cast<long>(a) * m;
        double* dst = F + static_cast<long>(rel[a]) * f;
        for (int b = a; b < m; ++b) dst[rel[b]] += src[b];
      }
    }
  } else {  // delayed columns shift the layout: positions through the map
    for (int q = 0; q < f; ++q) w.map[index[q]] = q;
    for (int e = s.entryStart[v]; e < s.entryStart[v + 1]; ++e) {
      const long t = s.entry[e];
      const int a = w.map[P.entryRow[t]], b = w.map[P.entryCol[t]];
      at(std::max(a, b), std::min(a, b)) += values[t];
    }
    for (size_t c = firstChild; c < w.stack.size(); ++c) {  // extend-add of the children's Schur complements
      const Workspace::Block& blk = w.stack[c];
      const int* ci = &w.stackIndices[blk.indices];
      const double* cv = &w.stackValues[blk.values];
      int* loc = w.location.data();
      bool increasing = true;
      for (int a = 0; a < blk.m; ++a) {
        loc[a] = w.map[ci[a]];
        increasing = increasing && (a == 0 || loc[a] > loc[a - 1]);
      }
      for (int a = 0; a < blk.m; ++a) {
        const double* src = cv + static_cast<long>(a) * blk.m;
        if (increasing) {  // (no delayed pivots in between: the child's order is the parent's)
          double* dst = F + static_cast<long>(loc[a]) * f;
          for (int b = a; b < blk.m; ++b) dst[loc[b]] += src[b];
        } else {
          for (int b = a; b < blk.m; ++b) at(std::max(loc[a], loc[b]), std::min(loc[a], loc[b])) += src[b];
        }
      }
    }
    for (int q = 0; q < f; ++q) w.map[index[q]] = -1;
  }
}

// Pairing: the analysis these values are factorised with. A weak diagonal (|a_ii| < u max_j |a_ij|: no
// 1×1 pivot) must be paired with a neighbour (a 2×2 pivot at hand in one front): the sequence's
// previous analysis (*last) while its pairs hold, else that of a fresh pairing. Needs w.diagonal and
// w.offDiagonalMax of these values.
std::shared_ptr<const Symbolic> pairedAnalysis(const std::shared_ptr<const Pattern>& pattern, const double* values, double u,
                                               Workspace& w, const long* last) {
  auto weak = [&](int i) { return std::abs(w.diagonal[i]) < u * w.offDiagonalMax[i]; };
  const Pattern& P = *pattern;
  const int n = P.n;
  std::shared_ptr<const Symbolic> symbolic;
  if (last && *last != 0) {  // the sequence's previous analysis, while its pairing holds
    symbolic = analyses.find([&](const Symbolic& s) { return s.serial == *last && s.pattern == pattern; });
    auto strong = [&](int i, int q) { return std::abs(values[P.aiEntry[q]]) >= kPairKept * w.offDiagonalMax[i]; };
    for (int i = 0; symbolic && i < n; ++i) {
      if (!weak(i)) continue;
      const Symbolic& kept = *symbolic;
      const int j = kept.partner[i];
      bool holds = false;
      if (j >= 0) {  // its pair, while the pair's entry stays strong
        const int* at = std::lower_bound(&P.ai[P.ap[i]], &P.ai[P.ap[i + 1]], j);
        holds = at != &P.ai[P.ap[i + 1]] && *at == j && strong(i, static_cast<int>(at - &P.ai[0]));
      } else if (P.ap[i + 1] - P.ap[i] == 1) {  // (a weak row's only entry is its largest: strong)
        // a slack's row newly weak (its only neighbour: its multiplier, a 2×2 pivot [ε a; a d] with
        // det ≈ −a²): a front's 2×2 search pairs them where that neighbour is fully summed, in the
        // row's own front or, the row delayed, in its parent's
        const int v = kept.nodeOf[i], multiplier = kept.nodeOf[P.ai[P.ap[i]]];
        holds = multiplier == v || multiplier == kept.parent[v];
      }
      if (!holds) symbolic = nullptr;
    }
  }
  if (!symbolic) {  // each weak diagonal with its largest free neighbour, the rows with fewest neighbours
                    // first (a slack has one: its multiplier)
    for (int i : P.byDegree) {
      if (!weak(i) || w.partner[i] >= 0) continue;
      int j = -1;
      double best = -1.0;
      for (int q = P.ap[i]; q < P.ap[i + 1]; ++q) {
        const double v = std::abs(values[P.aiEntry[q]]);
        if (w.partner[P.ai[q]] < 0 && v > best) best = v, j = P.ai[q];
      }
      if (j >= 0) w.partner[i] = j, w.partner[j] = i;
    }
    symbolic = analysisFor(pattern, w.partner);
  }
  return symbolic;
}

void putLong(int* where, long v) {
  where[0] = static_cast<int>(v & 0x7fffffff);
  where[1] = static_cast<int>(v >> 31);
}
long getLong(const int* where) { return static_cast<long>(where[0]) | (static_cast<long>(where[1]) << 31); }

}  // namespace

Result factorize(const std::shared_ptr<const Pattern>& pattern, const double* values, double u, double* factor,
                 long lreals, int* ifactor, long lints, long* last) {
  thread_local Workspace w;
  ++factorisationCount;
  const Pattern& P = *pattern;
  const int n = P.n;
  Result res;
  if (lints > 0) ifactor[0] = 0;  // no factor until this one is stored whole (a solve refuses until then)
  ensure(w.map, n);
  ensure(w.scale, n);
  ensure(w.partner, n);
  ensure(w.offDiagonalMax, n);
  ensure(w.diagonal, n);
  std::fill(w.map.begin(), w.map.begin() + n, -1);
  std::fill(w.scale.begin(), w.scale.begin() + n, 0.0);
  std::fill(w.diagonal.begin(), w.diagonal.begin() + n, 0.0);
  std::fill(w.partner.begin(), w.partner.begin() + n, -1);
  std::fill(w.offDiagonalMax.begin(), w.offDiagonalMax.begin() + n, 0.0);
  // diagonals, rows' largest entries (the zero-pivot test) and largest off-diagonal entries
  auto nonFinite = [&] {  // NaN or ±inf: no factorisation; the first such triplet named
    for (res.nonFinite = 0; std::isfinite(values[res.nonFinite]);) ++res.nonFinite;
    return res;
  };
  for (int t : P.diagonalEntries) {
    const int i = P.entryRow[t];
    const double v = std::abs(values[t]);
    if (!(v <= std::numeric_limits<double>::max())) return nonFinite();
    w.scale[i] = std::max(w.scale[i], v);
    w.diagonal[i] += values[t];
  }
  for (int t : P.offDiagonalEntries) {
    const int i = P.entryRow[t], j = P.entryCol[t];
    const double v = std::abs(values[t]);
    if (!(v <= std::numeric_limits<double>::max())) return nonFinite();
    w.offDiagonalMax[i] = std::max(w.offDiagonalMax[i], v), w.offDiagonalMax[j] = std::max(w.offDiagonalMax[j], v);
  }
  for (int i = 0; i < n; ++i) w.scale[i] = std::max(w.scale[i], w.offDiagonalMax[i]);
  const std::shared_ptr<const Symbolic> symbolic = pairedAnalysis(pattern, values, u, w, last);
  if (last) *last = symbolic->serial;
  const Symbolic& s = *symbolic;
  res.fronts = s.nodes;
  if (s.reals > lreals || s.ints > lints) {  // too small even without delayed pivots: ask at once
    res.reals = s.reals, res.ints = s.ints;
    return res;
  }
  for (int i = 0; i < n; ++i) w.scale[i] = std::max(w.scale[i], 1e-290);
  w.stack.clear();
  long stackValues = 0, stackIndices = 0;
  long realPos = 0, intPos = kHeader + s.nodes;
  res.reals = 0;
  res.ints = intPos;
  bool fits = lints >= intPos;
  // Per node, children before parents: assemble, pivot, update; store L's columns; push the contribution
  // block (the delayed columns first) for the parent.
  for (int v = 0; v < s.nodes; ++v) {
    const int nc = s.colStart[v + 1] - s.colStart[v], nr = s.rowStart[v + 1] - s.rowStart[v];
    const int nchild = s.children[v];
    const size_t firstChild = w.stack.size() - nchild;
    int ndel = 0;
    for (size_t c = firstChild; c < w.stack.size(); ++c) ndel += w.stack[c].delayed;
    const int nfs = nc + ndel, f = nfs + nr;
    ensure(w.front, static_cast<size_t>(f) * f);
    ensure(w.index, f);
    ensure(w.pivot, f);
    ensure(w.location, f);
    // the front in place, where its columns of L are stored, when the factor has room for all of it
    const bool inPlace = fits && realPos + static_cast<long>(f) * f <= lreals;
    double* F = inPlace ? factor + realPos : w.front.data();
    assembleFront(s, v, values, w, firstChild, ndel, F, f);
    int* index = w.index.data();
    if (nchild > 0) {
      stackValues = w.stack[firstChild].values;
      stackIndices = w.stack[firstChild].indices;
      w.stack.resize(firstChild);
    }
    const bool root = s.parent[v] == -1;
    ensure(w.product, static_cast<size_t>(f) * f);
    const FrontResult fr = pivotFront(F, f, nfs, root, u, index, w.pivot.data(), w.scale.data(), w.product.data());
    const int k = fr.eliminated;
    updateContribution(F, f, nfs, k, w.pivot.data(), w.product.data());
    res.negative += fr.negative;
    res.zero += fr.zero;
    res.delayed += nfs - k;
    res.maxFront = std::max(res.maxFront, f);
    // store L's columns and the node's record
    const long needReals = static_cast<long>(f) * k, needInts = kNodeHeader + f + k;
    if (fits && realPos + needReals <= lreals && intPos + needInts <= lints) {
      if (!inPlace) std::memcpy(factor + realPos, F, sizeof(double) * needReals);
      ifactor[kHeader + v] = static_cast<int>(intPos);
      int* node = ifactor + intPos;
      node[0] = f, node[1] = k;
      putLong(node + 2, realPos);
      std::memcpy(node + kNodeHeader, index, sizeof(int) * f);
      std::memcpy(node + kNodeHeader + f, w.pivot.data(), sizeof(int) * k);
    } else {
      fits = false;
    }
    realPos += needReals, intPos += needInts;
    // push the Schur complement (with the delayed columns first)
    const int m = f - k;
    if (!root && m > 0) {
      ensure(w.stackValues, static_cast<size_t>(stackValues + static_cast<long>(m) * m));
      ensure(w.stackIndices, static_cast<size_t>(stackIndices + m));
      double* dst = &w.stackValues[stackValues];
      for (int b = 0; b < m; ++b) {
        std::memcpy(dst + static_cast<long>(b) * m + b, F + static_cast<long>(k + b) * f + k + b, sizeof(double) * (m - b));
      }
      std::memcpy(&w.stackIndices[stackIndices], index + k, sizeof(int) * m);
      w.stack.push_back({stackValues, stackIndices, m, nfs - k, v});
      stackValues += static_cast<long>(m) * m, stackIndices += m;
    } else if (!root) {
      w.stack.push_back({stackValues, stackIndices, 0, 0, v});
    }
  }
  res.reals = realPos;
  res.ints = intPos;
  res.stored = fits;
  if (fits) {
    ifactor[0] = kMagic, ifactor[1] = n, ifactor[2] = s.nodes, ifactor[3] = res.zero;
  }
  return res;
}

namespace {
// A node's record in a stored factor: front size f, k pivots, L's columns, the front's variables,
// the pivot codes.
struct StoredNode {
  int f, k;
  const double* L;
  const int* index;
  const int* pivot;
};
StoredNode storedNode(const double* factor, const int* ifactor, int v) {
  const int* node = ifactor + ifactor[kHeader + v];
  const int* index = node + kNodeHeader;
  return {node[0], node[1], factor + getLong(node + 2), index, index + node[0]};
}
}  // namespace

bool solve(const double* factor, const int* ifactor, double* x, double* w) {
  if (ifactor[0] != kMagic) return false;
  const int nodes = ifactor[2];
  for (int v = 0; v < nodes; ++v) {  // forward: L y = b, then D z = y, node by node
    const auto [f, k, L, index, pivot] = storedNode(factor, ifactor, v);
    for (int q = 0; q < f; ++q) w[q] = x[index[q]];
    for (int p = 0; p < k;) {
      const double* l0 = L + static_cast<long>(p) * f;
      if (pivot[p] == 2) {
        const double* l1 = l0 + f;
        const double y0 = w[p], y1 = w[p + 1];
        for (int i = p + 2; i < f; ++i) w[i] -= l0[i] * y0 + l1[i] * y1;
        const double a = l0[p], b = l0[p + 1], c = l1[p + 1], det = a * c - b * b;
        w[p] = (c * y0 - b * y1) / det;
        w[p + 1] = (a * y1 - b * y0) / det;
        p += 2;
      } else if (pivot[p] == 1 && p + 1 < k && pivot[p + 1] == 1) {  // two 1×1 pivots in one pass
        const double* l1 = l0 + f;
        const double y0 = w[p], y1 = w[p + 1] - l0[p + 1] * y0;
        const V2 y0v = {y0, y0}, y1v = {y1, y1};
        int i = p + 2;
        for (; i + 2 <= f; i += 2) store(w + i, load(w + i) - (load(l0 + i) * y0v + load(l1 + i) * y1v));
        for (; i < f; ++i) w[i] -= l0[i] * y0 + l1[i] * y1;
        w[p] = y0 / l0[p];
        w[p + 1] = y1 / l1[p + 1];
        p += 2;
      } else {
        const double y = w[p];
        for (int i = p + 1; i < f; ++i) w[i] -= l0[i] * y;
        w[p] = pivot[p] == 1 ? y / l0[p] : 0.0;
        p += 1;
      }
    }
    for (int q = 0; q < f; ++q) x[index[q]] = w[q];
  }
  for (int v = nodes - 1; v >= 0; --v) {  // backward: Lᵀ x = z
    const auto [f, k, L, index, pivot] = storedNode(factor, ifactor, v);
    for (int q = 0; q < f; ++q) w[q] = x[index[q]];
    for (int p = k - 1; p >= 0; --p) {
      const double* l = L + static_cast<long>(p) * f;
      if (pivot[p] == 1 && p > 0 && pivot[p - 1] == 1) {  // two 1×1 pivots in one pass
        const double* l0 = l - f;
        V2 s0 = {0.0, 0.0}, s1 = {0.0, 0.0};
        int i = p + 1;
        for (; i + 2 <= f; i += 2) {
          const V2 wi = load(w + i);
          s0 += load(l0 + i) * wi, s1 += load(l + i) * wi;
        }
        double t0 = s0[0] + s0[1], t1 = s1[0] + s1[1];
        for (; i < f; ++i) t0 += l0[i] * w[i], t1 += l[i] * w[i];
        w[p] -= t1;
        w[p - 1] -= t0 + l0[p] * w[p];
        p -= 1;
        continue;
      }
      const int from = pivot[p] == 2 ? p + 2 : p + 1;  // (p + 1, p) of a 2×2 block is D's
      if (pivot[p] != 0 && from < f) {
        w[p] -= Eigen::Map<const Eigen::VectorXd>(l + from, f - from).dot(Eigen::Map<const Eigen::VectorXd>(w + from, f - from));
      }
    }
    for (int q = 0; q < k; ++q) x[index[q]] = w[q];
  }
  return true;
}

}  // namespace ocp::ldlt

namespace ocp {

SparseLdlt::SparseLdlt() = default;
SparseLdlt::~SparseLdlt() = default;

void SparseLdlt::analyse(int n, const std::vector<int>& rows, const std::vector<int>& cols) {
  if (rows.size() != cols.size()) throw std::invalid_argument("sparse LDLT: rows and cols differ in length");
  pattern_ = ldlt::patternOf(n, static_cast<long>(rows.size()), rows.data(), cols.data(), 0);
  keptAnalysis_ = 0;  // (the analysis waits for the values, which pair the weak diagonals)
}

bool SparseLdlt::factorize(const std::vector<double>& values, double threshold) {
  constexpr int kPasses = 3;
  if (!pattern_) throw std::logic_error("sparse LDLT: factorize before analyse");
  if (static_cast<long>(values.size()) != pattern_->nz) {
    throw std::invalid_argument("sparse LDLT: " + std::to_string(values.size()) + " values for " +
                                std::to_string(pattern_->nz) + " entries");
  }
  if (!(threshold > 0.0 && threshold <= 0.5)) {
    throw std::invalid_argument("sparse LDLT: threshold " + std::to_string(threshold) + " outside (0, 0.5]");
  }
  // The storage only grows: a pass that does not fit grows each array to the larger of what it holds
  // and what the pass asked for. One analysis and one set of values need a fixed size, so the third pass
  // fits at the latest (the first may ask for the layout without delays, the second for the delays,
  // which can need more integers and fewer reals). (Resizing to the last request alone could alternate
  // between the two requests for ever.)
  for (int pass = 0;; ++pass) {
    const ldlt::Result r = ldlt::factorize(pattern_, values.data(), threshold, reals_.data(),
                                           static_cast<long>(reals_.size()), ints_.data(), static_cast<long>(ints_.size()),
                                           &keptAnalysis_);
    if (r.nonFinite >= 0) {
      throw std::invalid_argument("sparse LDLT: entry " + std::to_string(r.nonFinite) + " at (" +
                                  std::to_string(pattern_->entryRow[r.nonFinite]) + ", " +
                                  std::to_string(pattern_->entryCol[r.nonFinite]) + ") is " +
                                  std::to_string(values[r.nonFinite]));
    }
    if (!r.stored) {  // the first factorisation, or delayed pivots made the factor larger
      if (pass == kPasses - 1) throw std::logic_error("sparse LDLT: the factor's size did not settle in 3 passes");
      reals_.resize(std::max<size_t>(reals_.size(), r.reals)), ints_.resize(std::max<size_t>(ints_.size(), r.ints));
      continue;
    }
    negative_ = r.negative, rank_ = pattern_->n - r.zero, delayed_ = r.delayed, fronts_ = r.fronts;
    factorEntries_ = r.reals;
    work_.resize(r.maxFront);
    return r.zero == 0;
  }
}

long SparseLdlt::analysesOnThisThread() { return ldlt::analysisCount; }
void SparseLdlt::forgetAnalysesOnThisThread() { ldlt::patterns.clear(), ldlt::analyses.clear(); }
long SparseLdlt::factorisationsOnThisThread() { return ldlt::factorisationCount; }

void SparseLdlt::solve(double* rhs) const {
  if (ints_.empty() || !ldlt::solve(reals_.data(), ints_.data(), rhs, work_.data())) {
    throw std::logic_error("sparse LDLT: solve without a factor (none yet, or the last factorisation failed)");
  }
}

}  // namespace ocp
