#include "ocp/formulation.hpp"

#include "ocp/ddp.hpp"

#include <gtest/gtest.h>

#include "support/numdiff.hpp"
#include "support/ocp_fixture.hpp"

using namespace ocp;
using testing_support::centralJacobianOf;

namespace {

struct Case {
  NodeSpec node;
  StateVector x;
  ControlVector u;
};

Case randomCase(const CentroidalFormulation& f, unsigned seed, Contacts contacts) {
  std::srand(seed);
  Case c;
  FootVectors r = zeroFeet();
  for (int i = 0; i < kFeet; ++i) {
    r[i] = soloConstants().shoulders[i] + 0.05 * Vector3::Random();
    r[i].z() = f.config().footholdHeight;
  }
  Vector12 xref = Vector12::Random();
  c.node = f.makeNode(contacts, r, xref);
  c.x = StateVector::Random(f.nx());
  c.x.head<3>() = Vector3(0.02, -0.01, 0.21) + 0.05 * Vector3::Random();
  if (f.nx() == 20) {
    for (int i = 0; i < kFeet; ++i) c.x.segment<2>(12 + 2 * i) = r[i].head<2>() + 0.1 * Eigen::Vector2d::Random();
  }
  c.u = ControlVector::Random(c.node.nu()) * 5.0;
  for (int j = 0; j < stanceCount(contacts); ++j) c.u[3 * j + 2] += 8.0;
  return c;
}

// A term's gradient and Hessian, as it ADDS them into the buffers given, against central differences
// of its value and of its gradient at v (and its value the same with and without them).
template <class Vec, class Mat, class Term>
void expectDerivativesMatch(const Term& term, const Vec& v) {
  const int n = static_cast<int>(v.size());
  Vec g = Vec::Zero(n);
  Mat H = Mat::Zero(n, n);
  EXPECT_DOUBLE_EQ(term(v, &g, &H), term(v, nullptr, nullptr));
  const Eigen::MatrixXd numG =
      centralJacobianOf([&](const Eigen::VectorXd& p) { return Eigen::VectorXd::Constant(1, term(p, nullptr, nullptr)); }, v);
  const Eigen::MatrixXd numH = centralJacobianOf(
      [&](const Eigen::VectorXd& p) {
        Vec gp = Vec::Zero(n);
        term(p, &gp, nullptr);
        return Eigen::VectorXd(gp);
      },
      v);
  EXPECT_NEAR((numG.transpose() - Eigen::VectorXd(g)).norm(), 0.0, 1e-7 * (1.0 + g.norm()));
  EXPECT_NEAR((numH - Eigen::MatrixXd(H)).norm(), 0.0, 1e-6 * (1.0 + H.norm())) << numH << "\n\n" << H;
}

class FormulationTest : public ::testing::TestWithParam<Variant> {
 protected:
  CentroidalFormulation f{OcpConfig{}, soloConstants(), GetParam()};
};

const Contacts kContactSets[] = {{true, false, false, true}, {false, true, true, false}, {true, true, true, true},
                                 {true, true, true, false}};

TEST_P(FormulationTest, DynamicsDerivativesMatchFiniteDifferences) {
  unsigned seed = 0;
  for (const Contacts& contacts : kContactSets) {
    const Case c = randomCase(f, ++seed, contacts);
    MatrixXX Fx(f.nx(), f.nx());
    MatrixXU Fu(f.nx(), c.node.nu());
    f.dynamicsDerivatives(c.node, c.x, c.u, Fx, Fu);
    auto next = [&](const StateVector& x, const ControlVector& u) {
      StateVector n(f.nx());
      f.dynamics(c.node, x, u, n);
      return Eigen::VectorXd(n);
    };
    const Eigen::MatrixXd numFx = centralJacobianOf([&](const Eigen::VectorXd& x) { return next(x, c.u); }, c.x);
    const Eigen::MatrixXd numFu = centralJacobianOf([&](const Eigen::VectorXd& u) { return next(c.x, u); }, c.u);
    EXPECT_TRUE(numFx.isApprox(Eigen::MatrixXd(Fx), 1e-8)) << variantName(GetParam()) << "\n" << numFx - Eigen::MatrixXd(Fx);
    EXPECT_TRUE(numFu.isApprox(Eigen::MatrixXd(Fu), 1e-8)) << variantName(GetParam());
  }
}

TEST_P(FormulationTest, DynamicsHessianMatchesFiniteDifferencesOfTheJacobian) {
  unsigned seed = 60;
  for (const Contacts& contacts : kContactSets) {
    const Case c = randomCase(f, ++seed, contacts);
    const int nx = f.nx(), nu = c.node.nu();
    const Vector12 lambda = Vector12::Random();
    MatrixUX H = MatrixUX::Zero(nu, nx);
    f.dynamicsHessian(c.node, lambda, H);
    // d/dx of (λᵀ Fu(x, u))ᵀ: the mixed second derivatives
    const Eigen::MatrixXd num = centralJacobianOf(
        [&](const Eigen::VectorXd& x) {
          MatrixXX Fx(nx, nx);
          MatrixXU Fu(nx, nu);
          f.dynamicsDerivatives(c.node, x, c.u, Fx, Fu);
          return Eigen::VectorXd(Fu.topRows<12>().transpose() * lambda);
        },
        c.x);
    EXPECT_NEAR((num - Eigen::MatrixXd(H)).norm(), 0.0, 1e-7 * (1.0 + num.norm())) << num << "\n\n" << H;
    if (GetParam() != Variant::Linear) {
      EXPECT_GT(H.norm(), 0.0);
    }
  }
}

TEST_P(FormulationTest, StructuredValueProductsEqualTheDenseOnes) {
  unsigned seed = 40;
  for (const Contacts& contacts : kContactSets) {
    const Case c = randomCase(f, ++seed, contacts);
    const int nx = f.nx(), nu = c.node.nu();
    ActionData d;
    d.resize(nx, nu);
    f.dynamicsDerivatives(c.node, c.x, c.u, d.Fx, d.Fu);
    const Eigen::MatrixXd R = Eigen::MatrixXd::Random(nx, nx);
    const MatrixXX V = R * R.transpose();
    MatrixXX W(nx, nx), FxVFx(nx, nx), Wd(nx, nx), FxVFxd(nx, nx);
    MatrixUX FuVFx(nu, nx), FuVFxd(nu, nx);
    MatrixUU FuVFu(nu, nu), FuVFud(nu, nu);
    f.valueProducts(d.Fx, d.Fu, V, W, FxVFx, FuVFx, FuVFu);
    struct Dense final : ActionModel {  // the generic products of the base class
      int nx() const override { return 0; }
      int nu() const override { return 0; }
      void calc(ActionData&, const Eigen::Ref<const StateVector>&, const Eigen::Ref<const ControlVector>&) const override {}
      void calcDiff(ActionData&, const Eigen::Ref<const StateVector>&, const Eigen::Ref<const ControlVector>&) const override {}
    } dense;
    dense.valueProducts(d, V, Wd, FxVFxd, FuVFxd, FuVFud);
    EXPECT_TRUE(W.isApprox(Wd, 1e-13));
    EXPECT_TRUE(FxVFx.isApprox(FxVFxd, 1e-13));
    EXPECT_TRUE(FuVFx.isApprox(FuVFxd, 1e-13));
    EXPECT_TRUE(FuVFu.isApprox(FuVFud, 1e-13));
  }
}

TEST_P(FormulationTest, LinearVariantIsLinearAndNonlinearOnesAreNot) {
  const Case c = randomCase(f, 3, {true, false, false, true});
  MatrixXX Fx(f.nx(), f.nx());
  MatrixXU Fu(f.nx(), c.node.nu());
  f.dynamicsDerivatives(c.node, c.x, c.u, Fx, Fu);
  MatrixXX Fx0 = Fx;
  f.dynamicsDerivatives(c.node, c.x, ControlVector::Zero(c.node.nu()), Fx0, Fu);
  // Fx depends on the forces exactly when the lever arm depends on the state
  EXPECT_EQ(Fx.isApprox(Fx0, 1e-15), GetParam() == Variant::Linear);
}

TEST_P(FormulationTest, CostGradientsAndHessiansMatchFiniteDifferences) {
  unsigned seed = 10;
  for (const Contacts& contacts : kContactSets) {
    const Case c = randomCase(f, ++seed, contacts);
    const int nx = f.nx();
    using Fn = std::function<double(const StateVector&, StateVector*, MatrixXX*)>;
    const Fn stateTerms[] = {
        [&](const StateVector& x, StateVector* g, MatrixXX* H) { return f.trackingCost(c.node, x, g, H); },
        [&](const StateVector& x, StateVector* g, MatrixXX* H) { return f.footholdCost(c.node, x, g, H); },
        [&](const StateVector& x, StateVector* g, MatrixXX* H) {
          double sum = 0.0;
          for (int i = 0; i < kFeet; ++i) sum += (1.0 + i) * f.kinematic(c.node, i, x, 1.0 + i, g, H);
          return sum;
        }};
    for (const Fn& term : stateTerms) expectDerivativesMatch<StateVector, MatrixXX>(term, StateVector(c.x));
    // force regularisation and the penalties: gradients (the friction rows are linear: GN is exact)
    using Fu = std::function<double(const ControlVector&, ControlVector*, MatrixUU*)>;
    const Fu controlTerms[] = {
        [&](const ControlVector& u, ControlVector* g, MatrixUU* H) { return f.forceCost(c.node, u, g, H); },
        [&](const ControlVector& u, ControlVector* g, MatrixUU* H) { return f.frictionPenalty(c.node, u, g, H); }};
    ControlVector uOut = c.u;  // the first stance foot pushed outside the pyramid and above f_max
    uOut[0] = 2.0 * std::abs(uOut[2]) + 3.0;
    uOut[2] = 30.0;
    for (const Fu& term : controlTerms) expectDerivativesMatch<ControlVector, MatrixUU>(term, uOut);
    EXPECT_GT(f.frictionPenalty(c.node, uOut, nullptr, nullptr), 0.0);  // the check above saw active rows
    // kinematic penalty, with the base lifted so that the limit is violated: the gradient (its Hessian
    // is Gauss–Newton by design)
    StateVector xHigh = c.x + StateVector::Unit(nx, 2) * 0.1;
    StateVector g = StateVector::Zero(nx);
    EXPECT_GT(f.kinematicPenalty(c.node, xHigh, &g, nullptr), 0.0);
    const Eigen::MatrixXd numG = centralJacobianOf(
        [&](const Eigen::VectorXd& x) { return Eigen::VectorXd::Constant(1, f.kinematicPenalty(c.node, x, nullptr, nullptr)); },
        xHigh);
    EXPECT_NEAR((numG.transpose() - Eigen::VectorXd(g)).norm(), 0.0, 1e-7 * (1.0 + g.norm()));
  }
}

// The augmented-Lagrangian terms ψ of the constrained DDP: value, gradient and (exact) Hessian, at
// points off the kinks, with rows of each of the four kinds in both families: violated, satisfied but
// still carrying a multiplier (λ + ρ g > 0), inactive (λ + ρ g < 0), and past the cap (λ + ρ g > λ_max:
// the linear, ℓ1 part).
TEST_P(FormulationTest, AugmentedLagrangianTermsMatchFiniteDifferences) {
  unsigned seed = 40;
  std::array<std::array<int, 4>, 2> kinds{};  // [friction, kinematic][violated, held, inactive, capped]
  const double rhoF = 0.3, rhoK = 20.0, capF = 6.0, capK = 2.0;
  for (const Contacts& contacts : kContactSets) {
    Case c = randomCase(f, ++seed, contacts);
    const int nu = c.node.nu();
    ControlVector u = c.u;
    u[0] = 2.0 * std::abs(u[2]) + 3.0;  // the first stance foot outside the pyramid
    StateVector x = c.x;
    x[2] = 0.17;  // low enough for the kinematic rows to be met, but for:
    // the first stance foot's foothold 0.2 m out: its kinematic row violated, the others satisfied
    int first = 0;
    while (!contacts[first]) ++first;
    if (f.nx() == 20) {
      x[12 + 2 * first] += 0.2;
    } else {
      c.node.footholds[first].x() += 0.2;
    }
    std::array<Eigen::Matrix<double, 6, 1>, kFeet> gf;
    Eigen::Vector4d gk;
    f.frictionRows(c.node, u, gf);
    f.kinematicRows(c.node, x, gk);
    // multipliers that give every kind: a row's λ from its value and a kind chosen by its index
    NodeMultipliers m;
    m.setZero();
    auto pick = [](double g, double rho, double cap, int which) {
      if (g > 0.0) return which % 2 ? 0.0 : std::max(0.0, cap - 0.5 * rho * g);  // plain or past the cap
      return which % 2 ? std::max(0.0, -rho * g + 0.05 * cap) : std::max(0.0, -rho * g - 0.05 * cap);
    };
    int index = static_cast<int>(seed);  // (which kind a row gets alternates from case to case)
    for (int i = 0; i < kFeet; ++i) {
      if (!contacts[i]) continue;
      for (int row = 0; row < 6; ++row) m.friction[i][row] = pick(gf[i][row], rhoF, capF, index++);
      m.kinematic[i] = pick(gk[i], rhoK, capK, index++);
    }
    auto classify = [&](int family, double g, double lambda, double rho, double cap) {
      const double shifted = lambda + rho * g;
      ASSERT_GT(std::abs(shifted), 1e-3 * cap) << "a kink within the finite-difference step";
      ASSERT_GT(std::abs(shifted - cap), 1e-3 * cap);
      ++kinds[family][shifted > cap ? 3 : g > 0 ? 0 : shifted > 0 ? 1 : 2];
    };
    for (int i = 0; i < kFeet; ++i) {
      if (!contacts[i]) continue;
      for (int row = 0; row < 6; ++row) classify(0, gf[i][row], m.friction[i][row], rhoF, capF);
      classify(1, gk[i], m.kinematic[i], rhoK, capK);
    }

    // friction over u, kinematic over x
    expectDerivativesMatch<ControlVector, MatrixUU>(
        [&](const ControlVector& v, ControlVector* g, MatrixUU* H) {
          return f.frictionAugmented(c.node, v, m, rhoF, capF, g, H);
        },
        u);
    expectDerivativesMatch<StateVector, MatrixXX>(
        [&](const StateVector& v, StateVector* g, MatrixXX* H) {
          return f.kinematicAugmented(c.node, v, m, rhoK, capK, g, H);
        },
        x);

    // λ = 0 and every row satisfied: ψ = 0, so the term adds nothing to the penalty-free problem
    NodeMultipliers none;
    none.setZero();
    ControlVector inside = ControlVector::Zero(nu);
    for (int j = 0; j < nu / 3; ++j) inside[3 * j + 2] = 10.0;
    EXPECT_EQ(f.frictionAugmented(c.node, inside, none, rhoF, capF, nullptr, nullptr), 0.0);
    none.stateRows = false;
    EXPECT_EQ(f.kinematicAugmented(c.node, x, none, rhoK, capK, nullptr, nullptr), 0.0);
  }
  for (int family = 0; family < 2; ++family) {
    for (int kind = 0; kind < 4; ++kind) EXPECT_GT(kinds[family][kind], 0) << "family " << family << ", kind " << kind;
  }
}

// The height bound z* − height_drop − p_z ≤ 0: its row, the DDP's penalty (the row is linear: its
// Gauss–Newton Hessian is exact) and the augmented term of each kind, against central differences.
TEST_P(FormulationTest, HeightBoundTermsMatchFiniteDifferences) {
  OcpConfig bounded;
  bounded.heightBound = HeightBound::On;
  const CentroidalFormulation f(bounded, soloConstants(), GetParam());
  const Case c = randomCase(f, 70, kContactSets[0]);
  const double drop = f.config().heightDrop, rho = 50.0, cap = 3.0;
  StateVector low = c.x, high = c.x;
  low[2] = c.node.xref[2] - drop - 0.01;   // 1 cm below the bound
  high[2] = c.node.xref[2] - drop + 0.01;  // 1 cm above it
  EXPECT_NEAR(f.height(c.node, low), 0.01, 1e-12);
  EXPECT_NEAR(f.height(c.node, high), -0.01, 1e-12);
  EXPECT_EQ(f.heightPenalty(c.node, high, nullptr, nullptr), 0.0);
  EXPECT_NEAR(f.heightPenalty(c.node, low, nullptr, nullptr), f.config().heightWeight * 1e-4, 1e-9);
  expectDerivativesMatch<StateVector, MatrixXX>(
      [&](const StateVector& x, StateVector* g, MatrixXX* H) { return f.heightPenalty(c.node, x, g, H); }, low);
  // violated, held (λ + ρ g > 0 above the bound), inactive, past the cap
  const std::pair<const StateVector*, double> kinds[] = {{&low, 0.1}, {&high, 1.0}, {&high, 0.1}, {&low, 2.9}};
  for (const auto& [x, lambda] : kinds) {
    NodeMultipliers m;
    m.setZero();
    m.height = lambda;
    expectDerivativesMatch<StateVector, MatrixXX>(
        [&](const StateVector& v, StateVector* g, MatrixXX* H) { return f.heightAugmented(c.node, v, m, rho, cap, g, H); },
        *x);
    m.stateRows = false;  // node 0: the row is a constant
    EXPECT_EQ(f.heightAugmented(c.node, *x, m, rho, cap, nullptr, nullptr), 0.0);
  }
}

// height_bound off (the default) never holds the bound; auto where the kinematic limit cannot be met
// standing at the reference height (every foot under its shoulder), so that any plan meeting it would
// crouch; on always.
TEST(Formulation, TheHeightBoundHoldsWhereTheLimitCannotBeMetStanding) {
  OcpConfig config;
  EXPECT_FALSE(CentroidalFormulation(config, soloConstants(), Variant::Linear).heightBounded());  // off by default
  config.kinematicLimit = 0.16;
  EXPECT_FALSE(CentroidalFormulation(config, soloConstants(), Variant::Linear).heightBounded());
  config.heightBound = HeightBound::Auto;
  const double reach = CentroidalFormulation(config, soloConstants(), Variant::Footsteps).standingReach();
  std::printf("standing reach %.4f m (CoM height %.4f m)\n", reach, soloConstants().comHeight);
  EXPECT_GT(reach, 0.18);
  EXPECT_LT(reach, 0.235);  // the default limit is met standing: no bound
  const std::pair<double, bool> cases[] = {{0.235, false}, {reach + 1e-9, false}, {reach - 1e-9, true}, {0.16, true}};
  for (const auto& [limit, bounded] : cases) {
    config.kinematicLimit = limit;
    EXPECT_EQ(CentroidalFormulation(config, soloConstants(), Variant::Linear).heightBounded(), bounded) << limit;
  }
  config.heightBound = HeightBound::On;
  config.kinematicLimit = 0.235;
  EXPECT_TRUE(CentroidalFormulation(config, soloConstants(), Variant::Linear).heightBounded());
  config.heightBound = HeightBound::Off;
  config.kinematicLimit = 0.16;
  const CentroidalFormulation off(config, soloConstants(), Variant::Linear);
  EXPECT_FALSE(off.heightBounded());
  StateVector low = StateVector::Zero(12);  // far below the bound: no penalty, no term, when off
  NodeSpec node;
  node.xref[2] = soloConstants().comHeight;
  NodeMultipliers m;
  m.setZero();
  EXPECT_EQ(off.heightPenalty(node, low, nullptr, nullptr), 0.0);
  EXPECT_EQ(off.heightAugmented(node, low, m, 1.0, 10.0, nullptr, nullptr), 0.0);
}

INSTANTIATE_TEST_SUITE_P(Variants, FormulationTest,
                         ::testing::Values(Variant::Linear, Variant::Nonlinear, Variant::Footsteps),
                         [](const auto& param) { return variantName(param.param); });

TEST(Formulation, StepTransitionsMoveOnlyTheTouchingDownFootholds) {
  const CentroidalFormulation f(OcpConfig{}, soloConstants(), Variant::Footsteps);
  const StepSpec step{{false, true, true, false}};
  ASSERT_EQ(step.nu(), 4);
  std::srand(5);
  const StateVector x = StateVector::Random(20);
  const ControlVector du = ControlVector::Random(4);
  StateVector next(20);
  f.stepDynamics(step, x, du, next);
  MatrixXX Fx(20, 20);
  MatrixXU Fu(20, 4);
  f.stepDerivatives(step, Fx, Fu);
  EXPECT_TRUE(next.isApprox(x + Fu * du, 1e-15));
  EXPECT_TRUE(Fx.isIdentity());
  EXPECT_TRUE((next - x).head<14>().isZero());  // FL untouched
  EXPECT_TRUE(next.segment<4>(14).isApprox(x.segment<4>(14) + du.head<4>()));
  EXPECT_TRUE((next - x).tail<2>().isZero());   // HR untouched
  const Eigen::MatrixXd numFu = centralJacobianOf(
      [&](const Eigen::VectorXd& d) {
        StateVector n(20);
        f.stepDynamics(step, x, d, n);
        return Eigen::VectorXd(n);
      },
      du);
  EXPECT_TRUE(numFu.isApprox(Eigen::MatrixXd(Fu), 1e-9));
}

TEST(Formulation, BallisticCentreOfMassUnderZeroForce) {
  // No stance foot: the discrete dynamics are the semi-implicit Euler of free fall, exactly.
  const CentroidalFormulation f(OcpConfig{}, soloConstants(), Variant::Nonlinear);
  const NodeSpec flight = f.makeNode({false, false, false, false}, zeroFeet(), Vector12::Zero());
  StateVector x = StateVector::Zero(12);
  x.head<3>() << 0.1, 0.2, 0.3;
  x.segment<3>(6) << 0.5, -0.2, 1.0;
  x.segment<3>(9) << 0.1, 0.2, -0.3;  // spins freely (the MPC model has no gyroscopic term)
  const StateVector x0 = x;
  const double dt = f.config().dt;
  const int n = 25;
  for (int k = 0; k < n; ++k) {
    StateVector next(12);
    f.dynamics(flight, x, ControlVector::Zero(0), next);
    x = next;
  }
  const Vector3 g(0, 0, -9.81);
  const double t = n * dt;
  const Vector3 p = x0.head<3>() + t * Vector3(x0.segment<3>(6)) + 0.5 * dt * dt * n * (n + 1) * g;
  EXPECT_TRUE(x.head<3>().isApprox(p, 1e-12));
  EXPECT_TRUE(x.segment<3>(6).isApprox(Vector3(x0.segment<3>(6)) + t * g, 1e-12));
  EXPECT_TRUE(x.segment<3>(9).isApprox(x0.segment<3>(9), 1e-15));
  // and the continuous parabola within the method's O(dt) error
  EXPECT_NEAR((x.head<3>() - (x0.head<3>() + t * Vector3(x0.segment<3>(6)) + 0.5 * t * t * g)).norm(),
              0.5 * 9.81 * dt * t, 1e-12);
}

TEST(Formulation, FrictionRowsAreThePyramidAndTheBounds) {
  const CentroidalFormulation f(OcpConfig{}, soloConstants(), Variant::Linear);
  const auto& C = f.frictionMatrix();
  const auto& b = f.frictionBound();
  auto inside = [&](const Vector3& force) { return ((C * force - b).array() <= 1e-12).all(); };
  EXPECT_TRUE(inside(Vector3(0.0, 0.0, 10.0)));
  EXPECT_TRUE(inside(Vector3(8.9, -8.9, 10.0)));
  EXPECT_FALSE(inside(Vector3(9.1, 0.0, 10.0)));
  EXPECT_FALSE(inside(Vector3(0.0, 0.0, 0.1)));   // below f_min = 0.2
  EXPECT_FALSE(inside(Vector3(0.0, 0.0, 25.1)));  // above f_max = 25
}

}  // namespace
