#include "ocp/ddp.hpp"

#include <gtest/gtest.h>

#include <memory>

#include "ocp/mpc.hpp"
#include "support/lq_kkt.hpp"
#include "support/ocp_fixture.hpp"

using namespace ocp;

namespace {

// A random LQ node: x⁺ = A x + B u + c, ℓ = ½ xᵀQx + ½ uᵀRu + qᵀx + uᵀSx.
class RandomLqModel final : public ActionModel {
 public:
  RandomLqModel(int nx, int nu, unsigned seed, bool terminal = false) : nx_(nx), nu_(terminal ? 0 : nu) {
    std::srand(seed);
    A_ = Eigen::MatrixXd::Identity(nx, nx) + 0.1 * Eigen::MatrixXd::Random(nx, nx);
    B_ = Eigen::MatrixXd::Random(nx, nu_);
    c_ = Eigen::VectorXd::Random(nx);
    const Eigen::MatrixXd Lq = Eigen::MatrixXd::Random(nx, nx), Lr = Eigen::MatrixXd::Random(nu_, nu_);
    Q_ = Lq * Lq.transpose() + Eigen::MatrixXd::Identity(nx, nx);
    R_ = Lr * Lr.transpose() + Eigen::MatrixXd::Identity(nu_, nu_);
    q_ = Eigen::VectorXd::Random(nx);
    S_ = 0.1 * Eigen::MatrixXd::Random(nu_, nx);
  }
  int nx() const override { return nx_; }
  int nu() const override { return nu_; }
  void calc(ActionData& d, const Eigen::Ref<const StateVector>& x, const Eigen::Ref<const ControlVector>& u) const override {
    const Eigen::VectorXd xv = x, uv = u;
    d.next = A_ * xv + B_ * uv + c_;
    d.cost = 0.5 * xv.dot(Q_ * xv) + 0.5 * uv.dot(R_ * uv) + q_.dot(xv) + uv.dot(S_ * xv);
  }
  void calcDiff(ActionData& d, const Eigen::Ref<const StateVector>& x, const Eigen::Ref<const ControlVector>& u) const override {
    const Eigen::VectorXd xv = x, uv = u;
    d.Fx = A_;
    d.Fu = B_;
    d.Lx = Q_ * xv + q_ + S_.transpose() * uv;
    d.Lu = R_ * uv + S_ * xv;
    d.Lxx = Q_;
    d.Luu = R_;
    d.Lux = S_;
  }

 private:
  int nx_, nu_;
  Eigen::MatrixXd A_, B_, Q_, R_, S_;
  Eigen::VectorXd c_, q_;
};

/// A random LQ problem of N nodes (the running models' addresses stay valid: reserved up front).
struct RandomLq {
  static constexpr int N = 15, nx = 8, nu = 4;
  std::vector<RandomLqModel> models;
  RandomLqModel terminal{nx, nu, 7, true};
  std::vector<const ActionModel*> running;
  RandomLq() {
    models.reserve(N);
    for (int k = 0; k < N; ++k) models.emplace_back(nx, nu, 100 + k);
    for (const auto& m : models) running.push_back(&m);
  }
};

TEST(Fddp, RandomLqProblemIsSolvedExactlyInOneIteration) {
  const RandomLq lq;
  const int N = RandomLq::N, nx = RandomLq::nx, nu = RandomLq::nu;
  const auto& running = lq.running;
  const auto& terminal = lq.terminal;
  FddpSolver solver(N);
  const StateVector x0 = StateVector::Random(nx);
  solver.setProblem(x0, running, terminal);
  // a guess that satisfies nothing: every gap open
  for (auto& x : solver.xs()) x = StateVector::Random(nx);
  for (auto& u : solver.us()) u = ControlVector::Random(nu);
  const std::vector<StateVector> xbar = solver.xs();
  const std::vector<ControlVector> ubar = solver.us();
  const DdpResult r = solver.solve(DdpSettings{});
  EXPECT_EQ(r.status, DdpStatus::Converged) << toString(r.status);
  EXPECT_EQ(r.iterations, 1);
  const auto kkt = testing_support::solveLqKkt(Eigen::VectorXd(x0), running, terminal, xbar, ubar);
  for (int k = 0; k <= N; ++k) EXPECT_TRUE(Eigen::VectorXd(solver.xs()[k]).isApprox(kkt.xs[k], 1e-8)) << k;
  for (int k = 0; k < N; ++k) EXPECT_TRUE(Eigen::VectorXd(solver.us()[k]).isApprox(kkt.us[k], 1e-8)) << k;
}

TEST(Fddp, OkOnlyForAPlanThatIsARolloutOfItsControls) {
  // out of iterations with the gaps still open is no plan; with them closed it is (the MPC's usual case)
  const RandomLq lq;
  const int nx = RandomLq::nx, nu = RandomLq::nu;
  FddpSolver solver(RandomLq::N);
  solver.setProblem(StateVector::Random(nx), lq.running, lq.terminal);
  for (auto& x : solver.xs()) x = StateVector::Random(nx);
  for (auto& u : solver.us()) u = ControlVector::Random(nu);
  DdpSettings none;
  none.maxIterations = 0;
  const DdpResult open = solver.solve(none);
  EXPECT_EQ(open.status, DdpStatus::MaxIterations);
  EXPECT_FALSE(open.feasible);
  EXPECT_GT(open.gap, 1e-3);
  EXPECT_FALSE(open.ok());
  const DdpResult closed = solver.solve(DdpSettings{});  // one exact step closes every gap
  EXPECT_TRUE(closed.feasible);
  EXPECT_TRUE(closed.ok());
  DdpResult failed;
  for (DdpStatus st : {DdpStatus::LineSearchFailed, DdpStatus::RegularizationFailed, DdpStatus::NotFinite}) {
    failed.status = st;
    failed.feasible = true;
    EXPECT_FALSE(failed.ok()) << toString(st);
  }
}

// Builds the MPC problem of one update (the same code path as DdpMpc) for direct inspection.
struct MpcCase {
  CentroidalFormulation f;
  std::unique_ptr<DdpMpc> owner;
  DdpMpc& mpc;
  MpcInput input;
  GaitSchedule gait{GaitType::Trot};
  MpcCase(Variant v, const Twist2d& ref, DdpSettings settings = {})
      : f(OcpConfig{}, soloConstants(), v), owner(std::make_unique<DdpMpc>(f, settings)), mpc(*owner) {
    input.height = soloComHeight();
    input.x0[2] = input.height;
    const FootVectors feet = feetUnderShoulders(0, 0, 0, f.config().footholdHeight);
    for (int i = 0; i < kFeet; ++i) input.feet[i] = feet[i];  // (a whole-array move trips a GCC 12 false warning)
    input.reference = ref;
    input.x0[6] = ref.vx;
    input.velocity = Vector3(ref.vx, ref.vy, 0.0);
  }
};

TEST(DdpMpc, LinearVariantWithoutActivePenaltyIsAnLqProblem) {
  MpcCase c(Variant::Linear, {0.3, 0.0, 0.2});
  const MpcSolution& s = c.mpc.update(c.input, c.gait);
  EXPECT_TRUE(s.ok);
  EXPECT_EQ(c.mpc.lastResult().status, DdpStatus::Converged);
  EXPECT_EQ(s.iterations, 1) << "an LQ problem takes one DDP step";
  // no penalty is active at the solution: it is the solution of the LQ problem (the KKT system)
  const FddpSolver& solver = c.mpc.solver();
  for (int k = 0; k < c.f.config().horizon; ++k) {
    const NodeSpec node = c.f.makeNode(s.contacts[k], s.footholds[k], s.reference[k]);
    StateVector x = s.states[k];
    EXPECT_EQ(c.f.kinematicPenalty(node, x, nullptr, nullptr), 0.0) << k;
    EXPECT_EQ(c.f.heightPenalty(node, x, nullptr, nullptr), 0.0) << k;
    ControlVector u(node.nu());
    for (int i = 0, j = 0; i < kFeet; ++i) {
      if (node.contacts[i]) u.segment<3>(3 * j++) = s.forceTrajectory[k][i];
    }
    EXPECT_EQ(c.f.frictionPenalty(node, u, nullptr, nullptr), 0.0) << k;
  }
  // the KKT solve of the same problem, built from the same nodes, linearised anywhere the penalties are
  // inactive (it is LQ there): the reference states, 5 N vertical forces
  CentroidalFormulation& f = c.f;
  std::vector<CentroidalRunningModel> running;
  std::vector<const ActionModel*> ptrs;
  std::vector<StateVector> xbar;
  std::vector<ControlVector> ubar;
  for (int k = 0; k < f.config().horizon; ++k) running.emplace_back(f);
  for (int k = 0; k < f.config().horizon; ++k) {
    running[k].setNode(f.makeNode(s.contacts[k], s.footholds[k], s.reference[k]));
    ptrs.push_back(&running[k]);
    xbar.push_back(StateVector(s.reference[k]));
    ControlVector u = ControlVector::Zero(running[k].nu());
    for (int j = 2; j < u.size(); j += 3) u[j] = 5.0;
    ubar.push_back(u);
  }
  xbar.push_back(StateVector(s.reference.back()));
  CentroidalTerminalModel terminal(f);
  terminal.setNode(f.makeNode(c.gait.at(f.config().horizon), s.footholds.back(), s.reference.back()));
  const auto kkt = testing_support::solveLqKkt(Eigen::VectorXd(c.input.x0), ptrs, terminal, xbar, ubar);
  double worst = 0.0;
  for (int k = 0; k <= f.config().horizon; ++k) {
    worst = std::max(worst, (Eigen::VectorXd(solver.xs()[k]) - kkt.xs[k]).norm());
  }
  for (int k = 0; k < f.config().horizon; ++k) {
    worst = std::max(worst, (Eigen::VectorXd(solver.us()[k]) - kkt.us[k]).norm() / 10.0);
  }
  std::printf("linear variant: DDP vs KKT, worst difference %.2e\n", worst);
  EXPECT_LT(worst, 1e-8);
}

TEST(DdpMpc, StandingStillTheStanceFeetCarryTheWeight) {
  for (Variant v : {Variant::Linear, Variant::Nonlinear, Variant::Footsteps}) {
    DdpSettings settings;
    settings.maxIterations = 50;
    MpcCase c(v, {0.0, 0.0, 0.0}, settings);
    const MpcSolution& s = c.mpc.update(c.input, c.gait);
    ASSERT_TRUE(s.ok) << variantName(v) << ": " << s.status;
    const double weight = soloConstants().mass * soloConstants().gravity;
    // A diagonal pair cannot hold the moment of a CoM off its support line with vertical forces alone:
    // each node uses some horizontal force (below the CoM it makes a moment), cancelling over the period.
    Eigen::Vector2d meanHorizontal = Eigen::Vector2d::Zero();
    for (int k = 0; k < c.f.config().horizon; ++k) {
      Vector3 total = Vector3::Zero();
      for (const Vector3& f : s.forceTrajectory[k]) total += f;
      meanHorizontal += total.head<2>() / c.f.config().horizon;
      EXPECT_NEAR(total.z(), weight, 0.03 * weight) << variantName(v) << " node " << k;
      EXPECT_LT(total.head<2>().norm(), 0.15 * weight);
      for (int i = 0; i < kFeet; ++i) {
        if (!s.contacts[k][i]) continue;
        EXPECT_GT(s.forceTrajectory[k][i].z(), 0.15 * weight) << variantName(v) << " foot " << i;  // both share
      }
    }
    EXPECT_LT(meanHorizontal.norm(), 0.02 * weight) << variantName(v);
    std::printf("%s standing: node 0 forces FL %.2f, HR %.2f N (weight %.2f N), mean horizontal %.3f N, %d iterations\n",
                variantName(v).c_str(), s.forces[0].z(), s.forces[3].z(), weight, meanHorizontal.norm(), s.iterations);
  }
}

TEST(DdpMpc, FootholdsGoUnderTheShouldersWhenNothingElsePulls) {
  DdpSettings settings;
  settings.maxIterations = 50;
  MpcCase c(Variant::Footsteps, {0.0, 0.0, 0.0}, settings);
  const MpcSolution& s = c.mpc.update(c.input, c.gait);
  ASSERT_TRUE(s.ok) << s.status;
  // FR and HL touch down at node 12: their optimised footholds against the shoulders' projections
  const int k = 12;
  for (int i : {1, 2}) {
    const Vector12& x = s.states[k];
    const Vector3 sh = Eigen::AngleAxisd(x[5], Vector3::UnitZ()) * soloConstants().shoulders[i];
    const Eigen::Vector2d offset = s.footholds[k][i].head<2>() - (x.head<2>() + sh.head<2>());
    std::printf("foot %d: optimised foothold − shoulder = (%.4f, %.4f) m\n", i, offset.x(), offset.y());
    EXPECT_LT(offset.norm(), 0.015);
  }
}

TEST(DdpMpc, OptimisedFootholdsMoveTheWayTheHeuristicPredicts) {
  for (const Twist2d ref : {Twist2d{0.4, 0.0, 0.0}, Twist2d{0.0, 0.3, 0.0}, Twist2d{-0.3, 0.0, 0.0}}) {
    MpcCase c(Variant::Footsteps, ref);
    const MpcSolution& s = c.mpc.update(c.input, c.gait);
    ASSERT_TRUE(s.ok) << s.status;
    // the heuristic's prediction for the touchdown at node 12: the shoulder plus (T/2) v + …
    MpcCase h(Variant::Nonlinear, ref);
    const MpcSolution& heuristic = h.mpc.update(h.input, h.gait);
    const int k = 12;
    for (int i : {1, 2}) {
      const Vector12& x = s.states[k];
      const Vector3 sh = Eigen::AngleAxisd(x[5], Vector3::UnitZ()) * soloConstants().shoulders[i];
      const Eigen::Vector2d optimised = s.footholds[k][i].head<2>() - (x.head<2>() + sh.head<2>());
      const Eigen::Vector2d predicted = heuristic.footholds[k][i].head<2>() -
                                        (heuristic.reference[k].head<2>() + sh.head<2>());
      std::printf("v* = (%.1f, %.1f): foot %d offset from the shoulder, optimised (%.3f, %.3f), heuristic (%.3f, %.3f)\n",
                  ref.vx, ref.vy, i, optimised.x(), optimised.y(), predicted.x(), predicted.y());
      EXPECT_GT(optimised.dot(predicted), 0.0);                    // the same direction
      EXPECT_GT(optimised.norm(), 0.3 * predicted.norm());         // and a comparable size
    }
  }
}

}  // namespace
