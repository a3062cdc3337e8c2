#include "centroidal_nlp.hpp"

#include <random>
#include <stdexcept>

namespace ocp {
namespace {

constexpr double kInfinity = 2e19;  // beyond Ipopt's nlp_lower/upper_bound_inf (1e19)

long long pairKey(int row, int col) { return (static_cast<long long>(row) << 32) | static_cast<unsigned>(col); }

}  // namespace

void CentroidalNlp::setup(const Vector12& x0, const Horizon& horizon, const FootVectors& feet) {
  const int N = static_cast<int>(horizon.nodes.size()) - 1;
  const bool footsteps = f_.variant() == Variant::Footsteps;
  const int nxa = f_.nx();
  x0_ = x0;
  nodes_.resize(N + 1);
  for (Node& nd : nodes_) nd.reset();  // (the entry lists keep their storage: no allocation per update)
  nonNegative_.clear();
  const double mu = f_.config().mu;
  rays_ << mu, mu, -mu, -mu, mu, -mu, mu, -mu, 1.0, 1.0, 1.0, 1.0;
  n_ = m_ = 0;
  std::array<int, kFeet> current{-1, -1, -1, -1};  // foothold pair in force per foot
  for (int k = 0; k <= N; ++k) {
    Node& nd = nodes_[k];
    nd.spec = horizon.nodes[k];
    nd.terminal = k == N;
    const Contacts& c = nd.spec.contacts;
    if (footsteps) {
      for (int i = 0; i < kFeet; ++i) {
        if (horizon.touchdown[k][i]) {
          nd.rNew[i] = n_;
          current[i] = n_;
          n_ += 2;
        }
        nd.rVar[i] = c[i] ? current[i] : -1;
        // a stance foot without a variable stands where it stood at node 0
        nd.rFixed[i] = (c[i] && current[i] < 0) ? feet[i] : horizon.footholds[k][i];
      }
    }
    if (k >= 1) nd.x = n_, n_ += 12;
    if (k < N) {
      nd.u = n_;
      for (int j = 0; j < nd.nl(); ++j) nonNegative_.push_back(n_ + j);
      n_ += nd.nl();
    }
    if (elastic_ && k >= 1) {  // beside the node's own variables: the KKT matrix stays banded
      nd.slack = n_;
      nd.slacks = stanceCount(c);
      for (int j = 0; j < nd.slacks; ++j) nonNegative_.push_back(n_ + j);
      n_ += nd.slacks;
      if (f_.heightBounded()) nd.heightSlack = n_, nonNegative_.push_back(n_++);
    }
    nd.localToGlobal.assign(nxa + nd.nl(), -1);
    for (int j = 0; j < 12; ++j) nd.localToGlobal[j] = nd.x >= 0 ? nd.x + j : -1;
    if (footsteps) {
      for (int i = 0; i < kFeet; ++i) {
        if (nd.rVar[i] < 0) continue;
        nd.localToGlobal[12 + 2 * i] = nd.rVar[i];
        nd.localToGlobal[13 + 2 * i] = nd.rVar[i] + 1;
      }
    }
    for (int j = 0; j < nd.nl(); ++j) nd.localToGlobal[nxa + j] = nd.u + j;
  }
  for (int k = 0; k <= N; ++k) {
    Node& nd = nodes_[k];
    const int nc = stanceCount(nd.spec.contacts);
    if (k < N) {
      nd.dyn = m_, m_ += 12;
      nd.fric = m_, m_ += nc;
    }
    if (k >= 1) nd.kin = m_, m_ += nc;
    if (k >= 1 && f_.heightBounded()) nd.height = m_++;
  }
  x.assign(n_, 0.0);
  zL.assign(n_, 0.0);
  zU.assign(n_, 0.0);
  lambda.assign(m_, 0.0);
  probeSparsity();
}

void CentroidalNlp::localPoint(const Node& nd, const double* z, StateVector& xa, ControlVector& u) const {
  xa.resize(f_.nx());
  xa.head<12>() = nd.x >= 0 ? Vector12(Eigen::Map<const Vector12>(z + nd.x)) : x0_;
  if (f_.variant() == Variant::Footsteps) {
    for (int i = 0; i < kFeet; ++i) {
      xa.segment<2>(12 + 2 * i) =
          nd.rVar[i] >= 0 ? Eigen::Vector2d(z[nd.rVar[i]], z[nd.rVar[i] + 1]) : Eigen::Vector2d(nd.rFixed[i].head<2>());
    }
  }
  u.resize(nd.nu());
  for (int j = 0; j < nd.nu() / 3; ++j) u.segment<3>(3 * j) = rays_ * Eigen::Map<const Eigen::Vector4d>(z + nd.u + kRays * j);
}

void CentroidalNlp::nodeHessian(const Node& nd, const StateVector& xa, const ControlVector& u, double sigma,
                                const double* lam, LocalMatrix& H) const {
  const int nxa = f_.nx(), nu = nd.nu(), nl = nd.nl();
  H.setZero(nxa + nl, nxa + nl);
  MatrixXX Hxx = MatrixXX::Zero(nxa, nxa);
  f_.trackingCost(nd.spec, xa, nullptr, &Hxx);
  f_.footholdCost(nd.spec, xa, nullptr, &Hxx);
  Hxx *= sigma;
  if (nd.kin >= 0) {
    for (int i = 0, j = 0; i < kFeet; ++i) {
      if (nd.spec.contacts[i]) f_.kinematic(nd.spec, i, xa, lam[nd.kin + j++], nullptr, &Hxx);
    }
  }
  H.topLeftCorner(nxa, nxa) = Hxx;
  if (nu > 0) {
    // in the forces u, then through u = G w (block diagonal, one G per stance foot)
    MatrixUU Huu = MatrixUU::Zero(nu, nu);
    f_.forceCost(nd.spec, u, nullptr, &Huu);
    // the dynamics rows g = x⁺ − f: their Hessian is −∇²f
    const Vector12 minusLambda = -Eigen::Map<const Vector12>(lam + nd.dyn);
    MatrixUX Hux = MatrixUX::Zero(nu, nxa);
    f_.dynamicsHessian(nd.spec, minusLambda, Hux);
    for (int a = 0; a < nu / 3; ++a) {
      const auto Hwx = (rays_.transpose() * Hux.middleRows<3>(3 * a)).eval();
      H.block(nxa + kRays * a, 0, kRays, nxa) = Hwx;
      H.block(0, nxa + kRays * a, nxa, kRays) = Hwx.transpose();
      for (int b = 0; b < nu / 3; ++b) {
        H.block<kRays, kRays>(nxa + kRays * a, nxa + kRays * b) =
            sigma * rays_.transpose() * Huu.block<3, 3>(3 * a, 3 * b) * rays_;
      }
    }
  }
}

std::uint32_t CentroidalNlp::shapeOf(const Node& nd) const {
  std::uint32_t key = 0;
  for (int i = 0; i < kFeet; ++i) key |= (nd.spec.contacts[i] ? 1u : 0u) << i | (nd.rVar[i] >= 0 ? 1u : 0u) << (4 + i);
  return key | (nd.x >= 0) << 8 | nd.terminal << 9 | (nd.dyn >= 0) << 10 | (nd.kin >= 0) << 11 | (nd.slacks > 0) << 12;
}

const CentroidalNlp::LocalPattern& CentroidalNlp::localPattern(const Node& nd) {
  const std::uint32_t key = shapeOf(nd);
  for (const auto& [k, pattern] : shapes_) {
    if (k == key) return pattern;
  }
  // Structural nonzeros, read off the formulation at a random point with random multipliers.
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  std::vector<double> z(n_), lam(m_);
  for (double& v : z) v = uni(rng);
  for (double& v : lam) v = uni(rng);
  const int nxa = f_.nx(), nu = nd.nu(), nloc = nxa + nd.nl();
  LocalPattern p;
  StateVector xa;
  ControlVector u;
  localPoint(nd, z.data(), xa, u);
  if (nd.dyn >= 0) {
    MatrixXX Fx(nxa, nxa);
    MatrixXU Fu(nxa, nu);
    f_.dynamicsDerivatives(nd.spec, xa, u, Fx, Fu);
    for (int r = 0; r < 12; ++r) {
      for (int c = 0; c < nloc; ++c) {
        const double v = c < nxa ? Fx(r, c) : (Fu.block<1, 3>(r, 3 * ((c - nxa) / kRays)) * rays_.col((c - nxa) % kRays))(0);
        if (v != 0.0 && nd.localToGlobal[c] >= 0) p.dynamics.push_back({r, c});
      }
    }
  }
  if (nd.kin >= 0) {
    for (int i = 0, j = 0; i < kFeet; ++i) {
      if (!nd.spec.contacts[i]) continue;
      StateVector g = StateVector::Zero(nxa);
      f_.kinematic(nd.spec, i, xa, 1.0, &g, nullptr);
      for (int c = 0; c < nxa; ++c) {
        if (g[c] != 0.0 && nd.localToGlobal[c] >= 0) p.kinematic.push_back({j, c});
      }
      ++j;
    }
  }
  LocalMatrix H;
  nodeHessian(nd, xa, u, 1.0, lam.data(), H);
  for (int a = 0; a < nloc; ++a) {
    for (int b = 0; b <= a; ++b) {
      if (H(a, b) != 0.0 && nd.localToGlobal[a] >= 0 && nd.localToGlobal[b] >= 0) p.hessian.push_back({a, b});
    }
  }
  shapes_.emplace_back(key, std::move(p));
  return shapes_.back().second;
}

void CentroidalNlp::probeSparsity() {
  const int nxa = f_.nx();
  nnzJac_ = 0;
  // The Hessian's entries (row ≥ col), each once. A pair of variables that are not both in several
  // nodes' blocks (the footholds are) comes from one node, once; the others go through an
  // open-addressing table (members, reused: no allocation once the sizes are reached).
  sharedVariable_.assign(n_, 0);
  std::size_t bound = 0;
  for (const Node& nd : nodes_) {
    for (int c = 0; c < nxa + nd.nl(); ++c) {
      if (nd.localToGlobal[c] >= 0 && sharedVariable_[nd.localToGlobal[c]] < 2) ++sharedVariable_[nd.localToGlobal[c]];
    }
  }
  for (const Node& nd : nodes_) {
    std::size_t shared = 0;
    for (int c = 0; c < nxa + nd.nl(); ++c) shared += nd.localToGlobal[c] >= 0 && sharedVariable_[nd.localToGlobal[c]] > 1;
    bound += shared * (shared + 1) / 2;
  }
  std::size_t capacity = 64;
  while (capacity < 2 * bound) capacity *= 2;
  sharedPairs_.assign(capacity, {-1, -1});
  const int shift = 64 - __builtin_ctzll(capacity);
  auto slotOf = [&](int row, int col) -> int {  // the entry's index, a new one if unseen
    const bool shared = sharedVariable_[row] > 1 && sharedVariable_[col] > 1;
    const long long key = pairKey(row, col);
    for (std::size_t h = (static_cast<unsigned long long>(key) * 0x9e3779b97f4a7c15ULL) >> shift; shared;
         h = (h + 1) & (capacity - 1)) {
      auto& [k, slot] = sharedPairs_[h];
      if (k == key) return slot;
      if (k == -1) {
        k = key, slot = static_cast<int>(hessRow_.size());
        break;
      }
    }
    hessRow_.push_back(row);
    hessCol_.push_back(col);
    return static_cast<int>(hessRow_.size()) - 1;
  };
  hessRow_.clear();
  hessCol_.clear();
  for (Node& nd : nodes_) {
    const LocalPattern& p = localPattern(nd);
    auto fits = [&](int local) {  // (a local column of the pattern is a variable of every node of its shape)
      if (nd.localToGlobal[local] < 0) throw std::logic_error("CentroidalNlp: a node's sparsity does not fit its shape");
      return local;
    };
    nd.jacDynamics.clear();
    nd.jacFriction.clear();
    nd.jacKinematic.clear();
    nd.hessian.clear();
    if (nd.dyn >= 0) {
      nd.identity = nnzJac_;  // the identity on x_{k+1}
      nnzJac_ += 12;
      for (const auto& [r, c] : p.dynamics) nd.jacDynamics.push_back({r, fits(c), nnzJac_++});
      for (int j = 0; j < nd.nu() / 3; ++j) {  // f_z = Σ w
        for (int c = 0; c < kRays; ++c) nd.jacFriction.push_back({j, nxa + kRays * j + c, nnzJac_++});
      }
    }
    if (nd.kin >= 0) {
      for (const auto& [j, c] : p.kinematic) nd.jacKinematic.push_back({j, fits(c), nnzJac_++});
      if (nd.slacks > 0) nd.jacSlack = nnzJac_, nnzJac_ += nd.slacks;  // −s
      if (nd.height >= 0) nd.jacHeight = nnzJac_, nnzJac_ += nd.heightSlack >= 0 ? 2 : 1;  // −p_z (−s_h)
    }
    for (const auto& [a, b] : p.hessian) {
      const int ga = nd.localToGlobal[fits(a)], gb = nd.localToGlobal[fits(b)];
      nd.hessian.push_back({a, b, slotOf(std::max(ga, gb), std::min(ga, gb))});
    }
  }
  nnzHess_ = static_cast<int>(hessRow_.size());
}

void CentroidalNlp::coldStart(const Horizon& h) {
  const double weight = f_.robot().mass * f_.robot().gravity;
  std::fill(zL.begin(), zL.end(), 0.0);
  std::fill(zU.begin(), zU.end(), 0.0);
  std::fill(lambda.begin(), lambda.end(), 0.0);
  const int N = nodes();
  for (int k = 0; k <= N; ++k) {
    const Node& nd = nodes_[k];
    if (nd.x >= 0) std::copy(h.xref[k].data(), h.xref[k].data() + 12, x.begin() + nd.x);
    for (int i = 0; i < kFeet; ++i) {
      if (nd.rNew[i] < 0) continue;
      x[nd.rNew[i]] = h.footholds[k][i].x();
      x[nd.rNew[i] + 1] = h.footholds[k][i].y();
    }
    const int nc = stanceCount(nd.spec.contacts);
    for (int j = 0; k < N && j < nd.nl(); ++j) {  // f = (0, 0, m g / n_c)
      x[nd.u + j] = weight / nc / kRays;
      zL[nd.u + j] = 1e-3;
    }
    // a slack's bound multiplier that of an inactive row, ρ − λ = ρ (with less, the first Newton step of a
    // warm start raises it ~10⁷-fold and the fraction-to-the-boundary rule cuts that step's primal part
    // to ~1e-7: one iteration lost per update)
    forEachSlack(nd, [&](int v, int, double rho) { x[v] = 0.0, zL[v] = rho; });
  }
}

double CentroidalNlp::costAt(const double* z) const {
  double cost = 0.0;
  StateVector xa;
  ControlVector u;
  for (const Node& nd : nodes_) {
    localPoint(nd, z, xa, u);
    cost += f_.trackingCost(nd.spec, xa, nullptr, nullptr) + f_.footholdCost(nd.spec, xa, nullptr, nullptr);
    if (!nd.terminal) cost += f_.forceCost(nd.spec, u, nullptr, nullptr);
  }
  return cost;
}

void CentroidalNlp::zeroSlacks() {
  for (const Node& nd : nodes_) forEachSlack(nd, [&](int v, int, double) { x[v] = 0.0; });
}

void CentroidalNlp::liftSlacks(double mu) {
  StateVector xa;
  ControlVector u;
  auto lift = [&](double value, int v, int row, double rho) {
    if (value <= x[v]) return;
    x[v] = value;
    if (mu <= 0.0) return;
    zL[v] = mu / value;
    lambda[row] = rho - zL[v];
  };
  for (const Node& nd : nodes_) {
    if (!elastic_ || nd.kin < 0) continue;
    localPoint(nd, x.data(), xa, u);
    for (int i = 0, j = 0; i < kFeet; ++i) {
      if (!nd.spec.contacts[i]) continue;
      lift(f_.kinematic(nd.spec, i, xa, 1.0, nullptr, nullptr), nd.slack + j, nd.kin + j, elasticWeight_);
      ++j;
    }
    if (nd.heightSlack >= 0) lift(f_.height(nd.spec, xa), nd.heightSlack, nd.height, heightElasticWeight_);
  }
}

void CentroidalNlp::readSolution(const Horizon& h, MpcSolution& s) const {
  const int N = nodes();
  s.reference = h.xref;
  s.states.resize(N + 1);
  s.footholds.resize(N + 1);
  s.contacts.resize(N + 1);
  s.forceTrajectory.resize(N);
  for (int k = 0; k <= N; ++k) {
    s.states[k] = stateAt(x.data(), k);
    s.contacts[k] = nodes_[k].spec.contacts;
    for (int i = 0; i < kFeet; ++i) s.footholds[k][i] = footholdAt(x.data(), k, i);
    for (int i = 0; k < N && i < kFeet; ++i) s.forceTrajectory[k][i] = forceAt(x.data(), k, i);
  }
  s.forces = s.forceTrajectory[0];
}

Vector12 CentroidalNlp::stateAt(const double* z, int k) const {
  return nodes_[k].x >= 0 ? Vector12(Eigen::Map<const Vector12>(z + nodes_[k].x)) : x0_;
}

Vector3 CentroidalNlp::forceAt(const double* z, int k, int foot) const {
  const Node& nd = nodes_[k];
  if (nd.terminal || !nd.spec.contacts[foot]) return Vector3::Zero();
  int j = 0;
  for (int i = 0; i < foot; ++i) j += nd.spec.contacts[i];
  return rays_ * Eigen::Map<const Eigen::Vector4d>(z + nd.u + kRays * j);
}

Vector3 CentroidalNlp::footholdAt(const double* z, int k, int foot) const {
  const Node& nd = nodes_[k];
  if (f_.variant() != Variant::Footsteps) return nd.spec.footholds[foot];
  if (nd.rVar[foot] >= 0) return {z[nd.rVar[foot]], z[nd.rVar[foot] + 1], f_.config().footholdHeight};
  return nd.rFixed[foot];
}

// ---------------------------------------------------------------- TNLP

bool CentroidalNlp::get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac, Ipopt::Index& nnz_h,
                                 IndexStyleEnum& style) {
  n = n_;
  m = m_;
  nnz_jac = nnzJac_;
  nnz_h = nnzHess_;
  style = C_STYLE;
  return true;
}

bool CentroidalNlp::get_bounds_info(Ipopt::Index, Ipopt::Number* xl, Ipopt::Number* xu, Ipopt::Index,
                                    Ipopt::Number* gl, Ipopt::Number* gu) {
  std::fill(xl, xl + n_, -kInfinity);
  std::fill(xu, xu + n_, kInfinity);
  for (int i : nonNegative_) xl[i] = 0.0;
  for (const Node& nd : nodes_) {
    const int nc = stanceCount(nd.spec.contacts);
    if (nd.dyn >= 0) {
      std::fill(gl + nd.dyn, gl + nd.dyn + 12, 0.0);
      std::fill(gu + nd.dyn, gu + nd.dyn + 12, 0.0);
      std::fill(gl + nd.fric, gl + nd.fric + nc, f_.config().fzMin);
      std::fill(gu + nd.fric, gu + nd.fric + nc, f_.config().fzMax);
    }
    if (nd.kin >= 0) {
      std::fill(gl + nd.kin, gl + nd.kin + nc, -kInfinity);
      std::fill(gu + nd.kin, gu + nd.kin + nc, 0.0);
      if (nd.height >= 0) gl[nd.height] = -kInfinity, gu[nd.height] = 0.0;
    }
  }
  return true;
}

bool CentroidalNlp::get_starting_point(Ipopt::Index, bool init_x, Ipopt::Number* x0, bool init_z, Ipopt::Number* z_L,
                                       Ipopt::Number* z_U, Ipopt::Index, bool init_lambda, Ipopt::Number* lambda0) {
  if (init_x) std::copy(x.begin(), x.end(), x0);
  if (init_z) std::copy(zL.begin(), zL.end(), z_L), std::copy(zU.begin(), zU.end(), z_U);
  if (init_lambda) std::copy(lambda.begin(), lambda.end(), lambda0);
  return true;
}

bool CentroidalNlp::eval_f(Ipopt::Index, const Ipopt::Number* z, bool, Ipopt::Number& obj) {
  obj = costAt(z);
  for (const Node& nd : nodes_) forEachSlack(nd, [&](int v, int, double rho) { obj += rho * z[v]; });
  return std::isfinite(obj);
}

bool CentroidalNlp::eval_grad_f(Ipopt::Index, const Ipopt::Number* z, bool, Ipopt::Number* grad) {
  std::fill(grad, grad + n_, 0.0);
  const int nxa = f_.nx();
  StateVector xa, gx;
  ControlVector u, gu;
  for (const Node& nd : nodes_) {
    localPoint(nd, z, xa, u);
    gx.setZero(nxa);
    f_.trackingCost(nd.spec, xa, &gx, nullptr);
    f_.footholdCost(nd.spec, xa, &gx, nullptr);
    for (int c = 0; c < nxa; ++c) {
      if (nd.localToGlobal[c] >= 0) grad[nd.localToGlobal[c]] += gx[c];
    }
    forEachSlack(nd, [&](int v, int, double rho) { grad[v] = rho; });
    if (nd.terminal) continue;
    gu.setZero(nd.nu());
    f_.forceCost(nd.spec, u, &gu, nullptr);
    for (int j = 0; j < nd.nu() / 3; ++j) {
      Eigen::Map<Eigen::Vector4d>(grad + nd.u + kRays * j) += rays_.transpose() * gu.segment<3>(3 * j);
    }
  }
  return true;
}

bool CentroidalNlp::eval_g(Ipopt::Index, const Ipopt::Number* z, bool, Ipopt::Index, Ipopt::Number* g) {
  StateVector xa, next;
  ControlVector u;
  for (int k = 0; k < static_cast<int>(nodes_.size()); ++k) {
    const Node& nd = nodes_[k];
    localPoint(nd, z, xa, u);
    if (nd.dyn >= 0) {
      next.resize(f_.nx());
      f_.dynamics(nd.spec, xa, u, next);
      const int xn = nodes_[k + 1].x;
      for (int j = 0; j < 12; ++j) g[nd.dyn + j] = z[xn + j] - next[j];
      for (int j = 0; j < nd.nu() / 3; ++j) g[nd.fric + j] = u[3 * j + 2];  // f_z
    }
    if (nd.kin >= 0) {
      for (int i = 0, j = 0; i < kFeet; ++i) {
        if (!nd.spec.contacts[i]) continue;
        g[nd.kin + j] = f_.kinematic(nd.spec, i, xa, 1.0, nullptr, nullptr) - (nd.slacks > 0 ? z[nd.slack + j] : 0.0);
        ++j;
      }
      if (nd.height >= 0) g[nd.height] = f_.height(nd.spec, xa) - (nd.heightSlack >= 0 ? z[nd.heightSlack] : 0.0);
    }
  }
  return true;
}

bool CentroidalNlp::eval_jac_g(Ipopt::Index, const Ipopt::Number* z, bool, Ipopt::Index, Ipopt::Index,
                               Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) {
  const int nxa = f_.nx();
  if (!values) {
    for (int k = 0; k < static_cast<int>(nodes_.size()); ++k) {
      const Node& nd = nodes_[k];
      for (int j = 0; nd.identity >= 0 && j < 12; ++j) {
        iRow[nd.identity + j] = nd.dyn + j;
        jCol[nd.identity + j] = nodes_[k + 1].x + j;
      }
      for (const Entry& en : nd.jacDynamics) iRow[en.index] = nd.dyn + en.localRow, jCol[en.index] = nd.localToGlobal[en.localCol];
      for (const Entry& en : nd.jacFriction) iRow[en.index] = nd.fric + en.localRow, jCol[en.index] = nd.localToGlobal[en.localCol];
      for (const Entry& en : nd.jacKinematic) iRow[en.index] = nd.kin + en.localRow, jCol[en.index] = nd.localToGlobal[en.localCol];
      for (int j = 0; j < nd.slacks; ++j) iRow[nd.jacSlack + j] = nd.kin + j, jCol[nd.jacSlack + j] = nd.slack + j;
      if (nd.height < 0) continue;
      iRow[nd.jacHeight] = nd.height, jCol[nd.jacHeight] = nd.x + 2;
      if (nd.heightSlack >= 0) iRow[nd.jacHeight + 1] = nd.height, jCol[nd.jacHeight + 1] = nd.heightSlack;
    }
    return true;
  }
  StateVector xa, g;
  ControlVector u;
  MatrixXX Fx;
  MatrixXU Fu;
  for (const Node& nd : nodes_) {
    localPoint(nd, z, xa, u);
    if (nd.dyn >= 0) {
      std::fill(values + nd.identity, values + nd.identity + 12, 1.0);
      Fx.resize(nxa, nxa);
      Fu.resize(nxa, nd.nu());
      f_.dynamicsDerivatives(nd.spec, xa, u, Fx, Fu);
      for (const Entry& en : nd.jacDynamics) {
        const int c = en.localCol - nxa;
        values[en.index] = -(c < 0 ? Fx(en.localRow, en.localCol)
                                   : (Fu.block<1, 3>(en.localRow, 3 * (c / kRays)) * rays_.col(c % kRays))(0));
      }
      for (const Entry& en : nd.jacFriction) values[en.index] = 1.0;
    }
    if (nd.kin >= 0) {
      int row = -1;
      for (int i = 0; i < kFeet; ++i) {
        if (!nd.spec.contacts[i]) continue;
        ++row;
        g.setZero(nxa);
        f_.kinematic(nd.spec, i, xa, 1.0, &g, nullptr);
        for (const Entry& en : nd.jacKinematic) {
          if (en.localRow == row) values[en.index] = g[en.localCol];
        }
      }
      if (nd.slacks > 0) std::fill(values + nd.jacSlack, values + nd.jacSlack + nd.slacks, -1.0);
      if (nd.height >= 0) std::fill(values + nd.jacHeight, values + nd.jacHeight + (nd.heightSlack >= 0 ? 2 : 1), -1.0);
    }
  }
  return true;
}

bool CentroidalNlp::eval_h(Ipopt::Index, const Ipopt::Number* z, bool, Ipopt::Number sigma, Ipopt::Index,
                           const Ipopt::Number* lam, bool, Ipopt::Index, Ipopt::Index* iRow, Ipopt::Index* jCol,
                           Ipopt::Number* values) {
  if (!values) {
    for (int s = 0; s < nnzHess_; ++s) iRow[s] = hessRow_[s], jCol[s] = hessCol_[s];
    return true;
  }
  std::fill(values, values + nnzHess_, 0.0);
  StateVector xa;
  ControlVector u;
  for (const Node& nd : nodes_) {
    localPoint(nd, z, xa, u);
    nodeHessian(nd, xa, u, sigma, lam, Hlocal_);
    for (const Entry& en : nd.hessian) values[en.index] += Hlocal_(en.localRow, en.localCol);
  }
  return true;
}

void CentroidalNlp::finalize_solution(Ipopt::SolverReturn status, Ipopt::Index, const Ipopt::Number* z,
                                      const Ipopt::Number* z_L, const Ipopt::Number* z_U, Ipopt::Index,
                                      const Ipopt::Number*, const Ipopt::Number* lambda0, Ipopt::Number obj,
                                      const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) {
  solverStatus = status;
  objective = obj;
  std::copy(z, z + n_, x.begin());
  std::copy(z_L, z_L + n_, zL.begin());
  std::copy(z_U, z_U + n_, zU.begin());
  std::copy(lambda0, lambda0 + m_, lambda.begin());
}

bool CentroidalNlp::intermediate_callback(Ipopt::AlgorithmMode, Ipopt::Index iter, Ipopt::Number, Ipopt::Number inf_pr,
                                          Ipopt::Number, Ipopt::Number mu, Ipopt::Number, Ipopt::Number, Ipopt::Number,
                                          Ipopt::Number, Ipopt::Index, const Ipopt::IpoptData*,
                                          Ipopt::IpoptCalculatedQuantities*) {
  iterations = iter;
  finalMu = mu;
  primalInfeasibility = inf_pr;
  if (std::chrono::steady_clock::now() > deadline) {
    deadlineHit = true;
    return false;
  }
  return true;
}

}  // namespace ocp
