#pragma once
#include <algorithm>
#include <cmath>
#include <string>

#include "robot/config.hpp"
#include "robot/model.hpp"
#include "ocp/types.hpp"

namespace ocp {

using robot::config::require;

/// The paper's three centroidal MPCs (Table I).
enum class Variant {
  Linear,     ///< heuristic footholds, lever arm r* − p* (reference CoM): an LQ problem with inequalities
  Nonlinear,  ///< heuristic footholds, lever arm r* − p (predicted CoM): bilinear dynamics
  Footsteps,  ///< optimised footholds r, lever arm r − p; footholds change at touchdown only
};
Variant parseVariant(const std::string& name);  ///< "linear", "nonlinear", "footsteps"; throws naming the value
std::string variantName(Variant v);

/// The footstep heuristic's form (eq. 11): the authors' code, or the paper as printed (docs/wbc.md).
enum class Heuristic { Code, Paper };

/// When plans are held above z* − height_drop (CentroidalFormulation::heightBounded): auto when the
/// kinematic limit cannot be met standing at the reference height, or always, or never (the default).
enum class HeightBound { Auto, On, Off };

/// Defaults in ocp/configs/default.yaml (kept equal by a test).
/// Every parameter of the centroidal OCP (the paper's values by default; `../shared` is not read: the
/// values are written here). Units SI; forces in N.
struct OcpConfig {
  double dt = 0.02;    ///< node spacing (s)
  int horizon = 24;    ///< running nodes (one trot period of 0.48 s)
  double mu = 0.9;     ///< friction coefficient assumed by the MPC (the ground has 1.0)
  double fzMin = 0.2;  ///< N, stance feet
  double fzMax = 25.0; ///< N
  double kinematicLimit = 0.235;  ///< d_lim (m): ‖shoulder − foothold‖ bound (80 % of the leg's reach)
  Vector12 stateWeights = (Vector12() << 2, 2, 10, 0.25, 0.25, 10, 0.2, 0.2, 0.2, 0, 0, 0.3).finished();
  double forceWeight = 5e-5;      ///< ℓ_f per component (N⁻²)
  double frictionWeight = 10.0;   ///< DDP penalty on the friction pyramid and f_z bounds (N⁻²); not from the paper
  double kinematicWeight = 1.5;   ///< DDP penalty on the kinematic limit (the authors' value)
  double footholdWeight = 0.5;    ///< ℓ_r, footstep variant (m⁻²); not given by the paper
  Heuristic heuristic = Heuristic::Code;  ///< code: the authors' form (T_stance/2, ½√(h/g), h the reference) | paper: eq. 11 as printed (T_swing/2, √(h/g), h measured); docs/wbc.md
  double heuristicGain = 0.03;    ///< k of the footstep heuristic (eq. 11)
  double heuristicClamp = 0.25;   ///< |foothold − shoulder| bound of the heuristic per axis (m)
  double footholdHeight = 0.0155; ///< z of a foothold: the foot frame (sphere centre) on flat ground (m)
  /// The height bound z ≥ z* − height_drop (m): the centroidal model would otherwise meet a kinematic
  /// limit by crouching, which the knees cannot follow. `height_bound` says when it holds (docs/ocp.md).
  HeightBound heightBound = HeightBound::Off;
  double heightDrop = 0.03;
  double heightWeight = 1e4;      ///< DDP penalty on the height bound (m⁻²); not from the paper

  template <class V>
  void fields(V& v) {
    v("dt", dt);
    v("horizon", horizon);
    v("mu", mu);
    v("fz_min", fzMin);
    v("fz_max", fzMax);
    v("kinematic_limit", kinematicLimit);
    v("state_weights", stateWeights);
    v("force_weight", forceWeight);
    v("friction_weight", frictionWeight);
    v("kinematic_weight", kinematicWeight);
    v("foothold_weight", footholdWeight);
    v("heuristic", heuristic);
    v("heuristic_gain", heuristicGain);
    v("heuristic_clamp", heuristicClamp);
    v("foothold_height", footholdHeight);
    v("height_bound", heightBound);
    v("height_drop", heightDrop);
    v("height_weight", heightWeight);
  }
  void validate() const {
    require(dt > 0.0 && dt <= 0.1, "dt", dt, "in (0, 0.1] s");
    require(horizon >= 2 && horizon <= 2000, "horizon", horizon, "in [2, 2000]");
    require(mu > 0.0 && std::isfinite(mu), "mu", mu, "> 0");
    require(fzMin >= 0.0 && fzMin < fzMax, "fz_min", fzMin, ">= 0 and below fz_max");
    require(kinematicLimit > 0.0, "kinematic_limit", kinematicLimit, "> 0");
    require(heightDrop > 0.0 && heightDrop <= 1.0, "height_drop", heightDrop, "in (0, 1] m");
    require((stateWeights.array() >= 0.0).all(), "state_weights", "all >= 0");
    for (auto [k, w] : {std::pair{"force_weight", forceWeight}, {"friction_weight", frictionWeight},
                        {"kinematic_weight", kinematicWeight}, {"foothold_weight", footholdWeight}, {"height_weight", heightWeight},
                        {"heuristic_gain", heuristicGain}, {"heuristic_clamp", heuristicClamp}}) {
      require(std::isfinite(w) && w >= 0.0, k, w, ">= 0");
    }
  }
};

/// What decides a solve's lateness and deadlines: the declared SolveTimeModel (simulated runs:
/// deterministic) or the wall clock (real-time runs).
enum class SolveClock { Model, Wall };
SolveClock parseSolveClock(const std::string& name);  ///< "model", "wall"; throws naming the value

/// The declared compute time of a solver, t = setup + per_iteration × iterations (s): what a solve is
/// taken to cost in a simulated run, so that lateness and iteration budgets do not depend on the
/// machine or its load. Defaults are measured medians of the footstep MPC on the reference machine
/// (Xeon 2.6 GHz, one core); each solver's settings carry its own.
struct SolveTimeModel {
  double setup = 0.0, perIteration = 0.0;
  double seconds(int iterations) const { return setup + perIteration * iterations; }
  /// The most iterations whose modelled time fits in `budget` s (at least 1).
  int iterationsWithin(double budget) const {
    return perIteration > 0.0 ? std::max(1, static_cast<int>(std::floor((budget - setup) / perIteration))) : 1 << 30;
  }
  template <class V>
  void fields(V& v) {
    v("setup", setup);
    v("per_iteration", perIteration);
  }
  void validate() const {
    require(setup >= 0.0 && setup <= 10.0, "setup", setup, "in [0, 10] s");
    require(perIteration >= 0.0 && perIteration <= 10.0, "per_iteration", perIteration, "in [0, 10] s");
  }
};

/// What the centroidal model needs of the robot, computed from robot::Model at a nominal posture.
struct RobotConstants {
  double mass = 0.0;
  Matrix3 inertia = Matrix3::Identity();  ///< composite inertia about the CoM, base frame (kg·m²)
  /// "Shoulders" relative to the CoM, base frame (m): above the foot of a vertical leg (x, y of the foot
  /// at q = 0: (±0.1946, ±0.14695) from the base origin), at the HAA height.
  std::array<Vector3, kFeet> shoulders{};
  Vector3 comInBase = Vector3::Zero();     ///< CoM in the base frame at the nominal posture (m)
  double comHeight = 0.0;                  ///< CoM above flat ground, standing on four feet at the nominal posture (m)
  double gravity = 9.81;                   ///< |g| (m/s²)

  /// From the model at joints qj (the walking posture q_init by default).
  static RobotConstants fromModel(const robot::Model& model, const Eigen::VectorXd& qj);
};

}  // namespace ocp

template <>
struct robot::config::EnumNames<ocp::Variant> {
  static constexpr std::pair<ocp::Variant, const char*> table[] = {
      {ocp::Variant::Linear, "linear"}, {ocp::Variant::Nonlinear, "nonlinear"}, {ocp::Variant::Footsteps, "footsteps"}};
};
template <>
struct robot::config::EnumNames<ocp::Heuristic> {
  static constexpr std::pair<ocp::Heuristic, const char*> table[] = {{ocp::Heuristic::Code, "code"},
                                                                    {ocp::Heuristic::Paper, "paper"}};
};
template <>
struct robot::config::EnumNames<ocp::HeightBound> {
  static constexpr std::pair<ocp::HeightBound, const char*> table[] = {
      {ocp::HeightBound::Auto, "auto"}, {ocp::HeightBound::On, "on"}, {ocp::HeightBound::Off, "off"}};
};
template <>
struct robot::config::EnumNames<ocp::SolveClock> {
  static constexpr std::pair<ocp::SolveClock, const char*> table[] = {{ocp::SolveClock::Model, "model"},
                                                                     {ocp::SolveClock::Wall, "wall"}};
};
