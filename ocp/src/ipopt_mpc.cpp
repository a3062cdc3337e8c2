#include "ocp/ipopt_mpc.hpp"

#include <coin/IpIpoptApplication.hpp>
#include <coin/IpIpoptData.hpp>
#include <coin/IpTimingStatistics.hpp>

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <utility>

#include "centroidal_nlp.hpp"
#include "ipopt_common.hpp"

namespace ocp {
namespace {
constexpr double kSeedWeight = 0.05;  // the least ray weight of a seeded force, as a fraction of f_z / 4
}  // namespace

std::mutex& ipoptMutex() {
  static std::mutex m;
  return m;
}

struct IpoptMpc::Impl {
  const CentroidalFormulation& f;
  IpoptSettings settings;
  SolveClock clock;
  int maxIter = 3000;  // Ipopt's max_iter of the options
  MpcSolution seedPlan;  // seed(): the next update's starting point
  bool seeded = false;
  enum class Start { Cold, Warm, Recovery, Seeded };
  static const char* startName(Start s) {
    switch (s) {
      case Start::Cold: return "cold";
      case Start::Warm: return "warm";
      case Start::Recovery: return "recovery";
      case Start::Seeded: return "seeded";
    }
    return "";
  }
  Start optionsStart = Start::Cold;  // the start and iteration budget the application's options are set for
  int optionsBudget = -1;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  Ipopt::SmartPtr<CentroidalNlp> nlp;
  Horizon horizon;
  int N;
  // the previous solution by role, for the shifted warm start
  struct Previous {
    bool valid = false;
    std::vector<Vector12> x, lamDyn;
    std::vector<FootVectors> r;
    std::vector<std::array<Eigen::Vector4d, kFeet>> w, zW;  // ray weights of the forces and their bound multipliers
    std::vector<std::array<double, kFeet>> lamFz, lamKin, slack, zSlack;
    struct HeightRow {
      double lambda = 0.0, slack = 0.0, zSlack = 0.0;  // its multiplier, its slack, the slack's bound multiplier
    };
    std::vector<HeightRow> height;
    std::vector<Contacts> contacts, touchdown;
    double maxSlack = 0.0;  // the largest elastic slack of the plan (m² or m)
  } prev;
  MpcSolution solution;

  Impl(const CentroidalFormulation& formulation, const IpoptSettings& s, SolveClock c)
      : f(formulation), settings(s), clock(c), N(formulation.config().horizon) {
    settings.validate();
    app = new Ipopt::IpoptApplication(false);
    setOptions(*app->Options(), settings.options);
    if (app->Initialize("") != Ipopt::Solve_Succeeded) throw std::runtime_error("Ipopt: Initialize failed");
    app->Options()->GetIntegerValue("max_iter", maxIter, "");  // (accepted by Ipopt above)
    setOptions(*app->Options(), settings.warmOptions);  // (checked)
    setOptions(*app->Options(), settings.recoveryOptions);  // (checked)
    setOptions(*app->Options(), settings.coldOptions);  // (checked)
    nlp = new CentroidalNlp(formulation, settings);
    prev.x.resize(N + 1), prev.lamDyn.resize(N + 1), prev.w.resize(N + 1), prev.zW.resize(N + 1), prev.r.resize(N + 1);
    prev.lamFz.resize(N + 1), prev.lamKin.resize(N + 1), prev.slack.resize(N + 1), prev.zSlack.resize(N + 1);
    prev.contacts.resize(N + 1), prev.touchdown.resize(N + 1), prev.height.resize(N + 1);
    solution.contacts.resize(N + 1);
    solution.footholds.resize(N + 1);
    solution.forceTrajectory.resize(N);
    solution.states.resize(N + 1);
  }

  ~Impl() {
    const auto lock = solverLock(settings);
    nlp = nullptr;
    app = nullptr;
  }

  // The starting point: the seed plan if one was given (seed()); else the cold start (the reference,
  // m g / n_c, zero multipliers) overwritten wherever the previous horizon has the same role one node
  // later (node k ← k + 1) by its primal and dual values: the shifted warm start.
  Start startingPoint() {
    CentroidalNlp& p = *nlp;
    p.coldStart(horizon);  // (its duals too: a cold start passes them, see IpoptSettings::coldOptions)
    if (std::exchange(seeded, false)) {
      startFromSeed();
      return Start::Seeded;
    }
    if (!settings.warmStart || !prev.valid) return Start::Cold;
    // the previous plan on the branch of x0's yaw (a heading that crossed ±π since then)
    const double yawOffset = yawUnwrapOffset(horizon.xref[0][5], prev.x[1][5]);
    for (int k = 0; k <= N; ++k) {
      const int from = std::min(k + 1, N);  // the node of the previous horizon at the same time
      const NodeSpec& node = horizon.nodes[k];
      if (p.varX(k) >= 0) {
        std::copy(prev.x[from].data(), prev.x[from].data() + 12, p.x.begin() + p.varX(k));
        p.x[p.varX(k) + 5] += yawOffset;
      }
      for (int i = 0; i < kFeet; ++i) {
        if (p.varFoothold(k, i) >= 0 && k + 1 <= N && prev.touchdown[k + 1][i]) {
          p.x[p.varFoothold(k, i)] = prev.r[k + 1][i].x();
          p.x[p.varFoothold(k, i) + 1] = prev.r[k + 1][i].y();
        }
      }
      if (k < N && k + 1 < N) {
        for (int j = 0; j < 12; ++j) p.lambda[p.rowDynamics(k) + j] = prev.lamDyn[k + 1][j];
        if (prev.contacts[k + 1] == node.contacts) {
          for (int i = 0, j = 0; i < kFeet; ++i) {
            if (!node.contacts[i]) continue;
            const int v = p.varU(k) + kRays * j;
            for (int c = 0; c < kRays; ++c) p.x[v + c] = prev.w[k + 1][i][c], p.zL[v + c] = prev.zW[k + 1][i][c];
            p.lambda[p.rowForce(k) + j] = prev.lamFz[k + 1][i];
            ++j;
          }
        }
      }
      if (p.rowKinematic(k) >= 0 && k + 1 <= N && prev.contacts[k + 1] == node.contacts) {
        for (int i = 0, j = 0; i < kFeet; ++i) {
          if (!node.contacts[i]) continue;
          p.lambda[p.rowKinematic(k) + j] = prev.lamKin[k + 1][i];
          if (p.varSlack(k) >= 0) p.x[p.varSlack(k) + j] = prev.slack[k + 1][i], p.zL[p.varSlack(k) + j] = prev.zSlack[k + 1][i];
          ++j;
        }
      }
      if (p.rowHeight(k) >= 0 && k + 1 <= N) {
        const Previous::HeightRow& h = prev.height[k + 1];
        p.lambda[p.rowHeight(k)] = h.lambda;
        if (p.varHeightSlack(k) >= 0) p.x[p.varHeightSlack(k)] = h.slack, p.zL[p.varHeightSlack(k)] = h.zSlack;
      }
    }
    // A row the shifted point violates beyond its slack (a node new to the horizon, a foot that landed
    // off its plan) gets its slack raised to it, the duals kept. (The duals of a violated row too, as for
    // a seed, made a walk at 1.5 m/s fall: a row barely violated by the shift got the elastic weight as
    // its multiplier.)
    if (settings.liftWarmSlacks) p.liftSlacks(0.0);
    return Start::Warm;
  }

  // A disturbance since the previous plan (a warm start then recovers): the measured x0's linear velocity
  // off the previous plan's at this time by more than recovery_deviation. Unless recover_after_least_violation,
  // not after a plan that used its elastic slacks (a limit the data make unreachable): without the height
  // bound its least-violating successors crouch, and a robot that took them up fell (a kinematic limit of
  // 0.16 m at 1 m/s); its warm starts stop at the budget and the fallback's plans stand in.
  bool disturbed(const Vector12& x0) const {
    constexpr double kSlackInUse = 1e-6;  // m²: an inactive row's slack is ~μ/ρ, a used one ≥ 1e-3
    if (!settings.recoverAfterLeastViolation && prev.maxSlack > kSlackInUse) return false;
    return settings.recoveryDeviation > 0.0 &&
           (x0.segment<3>(6) - prev.x[1].segment<3>(6)).cwiseAbs().maxCoeff() > settings.recoveryDeviation;
  }

  // The seed plan's states, footholds and forces (ray weights with t = w₀ − w₁ − w₂ + w₃ = 0, at least
  // kSeedWeight of f_z / 4 each: interior), central bound multipliers μ / w, zero constraint multipliers.
  void startFromSeed() {
    CentroidalNlp& p = *nlp;
    const double mu = f.config().mu, barrier = settings.seedMuInit;
    for (int k = 1; k <= N; ++k) std::copy(seedPlan.states[k].data(), seedPlan.states[k].data() + 12, p.x.begin() + p.varX(k));
    for (int k = 0; k <= N; ++k) {
      for (int i = 0; i < kFeet; ++i) {
        if (p.varFoothold(k, i) < 0) continue;
        p.x[p.varFoothold(k, i)] = seedPlan.footholds[k][i].x();
        p.x[p.varFoothold(k, i) + 1] = seedPlan.footholds[k][i].y();
      }
    }
    for (int k = 0; k < N; ++k) {
      for (int i = 0, j = 0; i < kFeet; ++i) {
        if (!horizon.nodes[k].contacts[i]) continue;
        const Vector3& fi = seedPlan.forceTrajectory[k][i];
        const double fz = std::max(fi.z(), 1.0), a = fi.x() / mu, b = fi.y() / mu, floor = kSeedWeight * fz / kRays;
        const double w[kRays] = {(fz + a + b) / 4, (fz + a - b) / 4, (fz - a + b) / 4, (fz - a - b) / 4};
        const int v = p.varU(k) + kRays * j;
        for (int c = 0; c < kRays; ++c) p.x[v + c] = std::max(w[c], floor), p.zL[v + c] = barrier / p.x[v + c];
        ++j;
      }
    }
    p.liftSlacks(barrier);
  }

  void store() {
    const CentroidalNlp& p = *nlp;
    prev.maxSlack = 0.0;
    for (int k = 0; k <= N; ++k) {
      const NodeSpec& node = horizon.nodes[k];
      prev.contacts[k] = node.contacts;
      prev.touchdown[k] = horizon.touchdown[k];
      prev.x[k] = p.stateAt(p.x.data(), k);
      for (int i = 0, j = 0; i < kFeet; ++i) {
        prev.r[k][i] = p.footholdAt(p.x.data(), k, i);
        if (k < N && node.contacts[i]) {
          const int v = p.varU(k) + kRays * j;
          for (int c = 0; c < kRays; ++c) prev.w[k][i][c] = p.x[v + c], prev.zW[k][i][c] = p.zL[v + c];
          prev.lamFz[k][i] = p.lambda[p.rowForce(k) + j];
        }
        if (p.rowKinematic(k) >= 0 && node.contacts[i]) prev.lamKin[k][i] = p.lambda[p.rowKinematic(k) + j];
        if (p.varSlack(k) >= 0 && node.contacts[i]) {
          prev.slack[k][i] = p.x[p.varSlack(k) + j], prev.zSlack[k][i] = p.zL[p.varSlack(k) + j];
          prev.maxSlack = std::max(prev.maxSlack, prev.slack[k][i]);
        }
        if (node.contacts[i]) ++j;
      }
      if (p.rowHeight(k) >= 0) {
        const int v = p.varHeightSlack(k);
        prev.height[k] = {p.lambda[p.rowHeight(k)], v >= 0 ? p.x[v] : 0.0, v >= 0 ? p.zL[v] : 0.0};
        prev.maxSlack = std::max(prev.maxSlack, prev.height[k].slack);
      }
      if (k < N) {
        for (int j = 0; j < 12; ++j) prev.lamDyn[k][j] = p.lambda[p.rowDynamics(k) + j];
      }
    }
  }

  // Only a warm start has the warm deadline; a seeded one starts like it, at its own barrier.
  Ipopt::ApplicationReturnStatus solve(Start start) {
    const auto lock = solverLock(settings);
    const bool warm = start == Start::Warm || start == Start::Recovery;
    const double deadline = warm ? settings.deadline : settings.coldDeadline;
    nlp->deadlineHit = false;
    nlp->iterations = 0;
    nlp->deadline = std::chrono::steady_clock::time_point::max();
    int iterationBudget = maxIter;
    if (deadline > 0.0 && clock == SolveClock::Wall) {
      nlp->deadline = std::chrono::steady_clock::now() +
                      std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(deadline));
    } else if (deadline > 0.0) {
      iterationBudget = std::min(maxIter, settings.timeModel.iterationsWithin(deadline));
    }
    // the options of this kind of start (set only when it differs from the previous solve's)
    if (start != optionsStart || iterationBudget != optionsBudget) {
      if (warm) {
        setOptions(*app->Options(), settings.warmOptions);
        if (start == Start::Recovery) setOptions(*app->Options(), settings.recoveryOptions);
      } else if (start == Start::Seeded) {
        setOptions(*app->Options(), settings.warmOptions);
        app->Options()->SetNumericValue("mu_init", settings.seedMuInit);  // (validated: in (0, 1])
      } else {
        setOptions(*app->Options(), settings.coldOptions);
        const auto mu = settings.options.find("mu_init");
        setOption(*app->Options(), "mu_init", mu == settings.options.end() ? "0.1" : mu->second);
      }
      setOption(*app->Options(), "max_iter", std::to_string(iterationBudget));
      optionsStart = start, optionsBudget = iterationBudget;
    }
    const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(nlp)));
    // the iteration budget of the model clock ran out before Ipopt's own max_iter: a deadline
    if (status == Ipopt::Maximum_Iterations_Exceeded && iterationBudget < maxIter) nlp->deadlineHit = true;
    return status;
  }
};

IpoptMpc::IpoptMpc(const CentroidalFormulation& formulation, const IpoptSettings& settings, SolveClock clock)
    : formulation_(formulation), impl_(std::make_unique<Impl>(formulation, settings, clock)) {}

IpoptMpc::~IpoptMpc() = default;

void IpoptMpc::reset() { impl_->prev.valid = false; }

void IpoptMpc::seed(const MpcSolution& plan) {
  Impl& m = *impl_;
  const std::size_t n = static_cast<std::size_t>(m.N) + 1;
  if (plan.states.size() != n || plan.footholds.size() != n || plan.forceTrajectory.size() + 1 != n) {
    throw std::invalid_argument("IpoptMpc::seed: a plan of " + std::to_string(plan.states.size()) +
                                " nodes for a horizon of " + std::to_string(n));
  }
  m.seedPlan.states = plan.states;  // (assignments into the kept vectors: no allocation after the first)
  m.seedPlan.footholds = plan.footholds;
  m.seedPlan.forceTrajectory = plan.forceTrajectory;
  m.seeded = true;
}

double IpoptMpc::lastMu() const { return impl_->nlp->finalMu; }

IpoptMpc::Timing IpoptMpc::lastTiming() const {
  const Ipopt::SmartPtr<Ipopt::IpoptData> data = impl_->app->IpoptDataObject();
  if (!Ipopt::IsValid(data)) return {};
  Ipopt::TimingStatistics& t = data->TimingStats();
  return {t.OverallAlgorithm().TotalWallclockTime(), t.StdAugSystemSolverMultiSolve().TotalWallclockTime(),
          t.LinearSystemSymbolicFactorization().TotalWallclockTime(), t.LinearSystemFactorization().TotalWallclockTime(),
          t.LinearSystemBackSolve().TotalWallclockTime()};
}

const MpcSolution& IpoptMpc::update(const MpcInput& input, const GaitSchedule& gait) {
  Impl& m = *impl_;
  const auto start = std::chrono::steady_clock::now();
  planHorizon(formulation_, input, gait, m.horizon);
  m.nlp->setup(input.x0, m.horizon, input.feet);
  Impl::Start from = m.startingPoint();
  if (from == Impl::Start::Warm && m.disturbed(input.x0)) from = Impl::Start::Recovery;
  const Ipopt::ApplicationReturnStatus status = m.solve(from);
  if (status == Ipopt::Invalid_Option) {  // (each option was accepted alone: their combination is not)
    throw robot::config::ConfigError(std::string("Ipopt refused the combination of its options for a ") +
                                     Impl::startName(from) +
                                     " start (options, warm_options, recovery_options, cold_options); "
                                     "options.print_level 5 shows which");
  }
  const CentroidalNlp& p = *m.nlp;
  MpcSolution& s = m.solution;
  s.status = statusName(status, p.deadlineHit);
  s.ok = status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level;
  if (p.deadlineHit && p.iterations > 0 && p.primalInfeasibility <= m.settings.feasibleAtDeadline) {
    s.ok = true;
    s.status = "feasible-at-deadline";
  }
  s.iterations = p.iterations;
  s.start = Impl::startName(from);
  s.cost = p.ocpCost();  // (Ipopt's own objective is of its relaxed bounds and includes ρ Σ s)
  p.readSolution(m.horizon, s);
  // A converged solve, or one its deadline (iteration budget) stopped, seeds the next warm start: the
  // stopped iterate is interior and on its way (the next update continues from it instead of paying a
  // cold start). Any other failure (infeasible, diverging, restoration failed) is never warm-started from.
  if (s.ok || p.deadlineHit) {
    m.store();
    m.prev.valid = true;
  } else {
    m.prev.valid = false;
  }
  s.solveSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  s.modelSeconds = m.settings.timeModel.seconds(s.iterations);
  return s;
}

std::string IpoptMpc::checkDerivatives(const MpcInput& input, const GaitSchedule& gait) {
  Impl& m = *impl_;
  planHorizon(formulation_, input, gait, m.horizon);
  m.nlp->setup(input.x0, m.horizon, input.feet);
  m.prev.valid = false;
  (void)m.startingPoint();
  for (double& v : m.nlp->x) v += 1e-2;  // away from the reference, where some terms vanish
  m.nlp->zeroSlacks();  // (ρ s would make the objective ~1e4 and drown its small gradient entries in round-off)
  const std::string path = "/tmp/solo12_ipopt_derivative_check_" + std::to_string(::getpid()) + ".txt";
  {
    // Ipopt opens its output file in Initialize: a separate application
    const auto lock = solverLock(impl_->settings);
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = new Ipopt::IpoptApplication(false);
    Ipopt::OptionsList& o = *app->Options();
    setOption(o, "derivative_test", "second-order");
    setOption(o, "derivative_test_tol", "1e-5");
    setOption(o, "derivative_test_print_all", "no");
    // at our point, not a random one 10 away (where the objective is ~1e4 and small gradient entries
    // drown in the finite differences' round-off)
    setOption(o, "point_perturbation_radius", "0");
    setOption(o, "max_iter", "0");
    setOption(o, "output_file", path);
    setOption(o, "file_print_level", "5");
    setOption(o, "print_level", "0");
    setOption(o, "sb", "yes");
    if (app->Initialize("") != Ipopt::Solve_Succeeded) throw std::runtime_error("Ipopt: Initialize failed");
    app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(m.nlp)));
  }
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  std::remove(path.c_str());
  return text.str();
}

}  // namespace ocp
