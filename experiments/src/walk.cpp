#include "experiments/walk.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "experiments/plot.hpp"
#include "experiments/replay.hpp"
#include "run_folder.hpp"
#include "ocp/offline.hpp"
#include "robot/estimator.hpp"
#include "robot/solo12.hpp"
#include "sim/bullet_simulation.hpp"

namespace experiments {

using detail::File;
using detail::headingVelocity;
using detail::percentile;
using detail::quote;
using detail::writeMetadata;
using detail::writeMpcLog;
using robot::Matrix3;
using robot::Vector3;

void validateScenario(const std::string& scenario, const std::vector<ocp::VelocityProfile::Knot>& knots, double timeScale) {
  using robot::config::require;
  require(scenario == "forward" || scenario == "s-curve" || scenario == "stand" || scenario == "turn" || scenario == "custom",
          "scenario", scenario, "forward, s-curve, stand, turn or custom");
  require(scenario != "custom" || knots.size() >= 2, "knots", "at least two knots for a custom scenario");
  require(scenario == "custom" || knots.empty(), "knots", "only with scenario: custom");
  for (std::size_t i = 1; i < knots.size(); ++i) {
    require(knots[i].t > knots[i - 1].t, "knots[" + std::to_string(i) + "].t", knots[i].t,
            "after the previous knot's t = " + std::to_string(knots[i - 1].t));
  }
  require(timeScale > 0.0 && timeScale <= 100.0, "time_scale", timeScale, "in (0, 100]");
  require(scenarioProfile(scenario, knots, timeScale).duration() <= 3600.0, "time_scale", timeScale,
          "such that the scenario lasts at most 3600 s");
}

ocp::VelocityProfile scenarioProfile(const std::string& scenario, const std::vector<ocp::VelocityProfile::Knot>& knots,
                                     double timeScale) {
  std::vector<ocp::VelocityProfile::Knot> k = scenario == "custom" ? knots : ocp::VelocityProfile::named(scenario).knots();
  for (auto& knot : k) knot.t *= timeScale;
  return ocp::VelocityProfile(k);
}

void WalkConfig::validate() const {
  using robot::config::require;
  const auto isNamed = [](const std::string& n) { return n == "forward" || n == "s-curve" || n == "stand" || n == "turn"; };
  require(scenario == "offline" || isNamed(scenario) || scenario == "custom", "scenario", scenario,
          "forward, s-curve, stand, turn, custom or offline");
  require(isNamed(offlineScenario), "offline_scenario", offlineScenario, "forward, s-curve, stand or turn");
  validateScenario(scenario == "offline" ? offlineScenario : scenario, knots, timeScale);
  require(duration >= 0.0 && duration <= 3600.0, "duration", duration, "in [0, 3600] s");
  const ocp::VelocityProfile reference = profile();
  controller.validate();
  sim.validate();
  if (controller.gait == "static") {
    for (const auto& k : reference.knots()) {
      require(k.vx == 0.0 && k.vy == 0.0 && k.wz == 0.0, "controller.gait", controller.gait,
              "trot or walk for a moving reference ('static' keeps every foot down: standing only)");
    }
  }
  robot::config::require(std::abs(sim.controlPeriod - controller.estimator.dt) < 1e-12, "sim.control_period",
                         sim.controlPeriod, "equal to controller.estimator.dt");
}

ocp::VelocityProfile WalkConfig::profile() const {
  return scenarioProfile(scenario == "offline" ? offlineScenario : scenario, knots, timeScale);
}

namespace {

double component(const ocp::VelocityProfile::Knot& k, int c) { return c == 0 ? k.vx : c == 1 ? k.vy : k.wz; }

// Component c of the reference: commanded or not, its peak, and its hold phase (see ComponentTracking).
ComponentTracking holdPhase(const ocp::VelocityProfile& p, int c, double end) {
  const auto& k = p.knots();
  ComponentTracking t;
  for (const auto& knot : k) {
    if (std::abs(component(knot, c)) > std::abs(t.peak)) t.peak = component(knot, c);
  }
  t.commanded = std::abs(t.peak) > 1e-9;
  t.holdEnd = end;
  if (!t.commanded) return t;
  const double peak = std::abs(t.peak);
  double best = -1.0;
  for (std::size_t i = 0; i < k.size(); ++i) {
    const double v = component(k[i], c);
    if (std::abs(std::abs(v) - peak) > 1e-9) continue;
    std::size_t j = i;
    while (j + 1 < k.size() && std::abs(component(k[j + 1], c) - v) < 1e-9) ++j;
    const double t1 = std::min(end, j + 1 == k.size() ? end : k[j].t);
    if (t1 - k[i].t > best) best = t1 - k[i].t, t.holdStart = k[i].t, t.holdEnd = t1;
    i = j;
  }
  return t;
}

std::string describeCommand(const std::array<ComponentTracking, 3>& tracking) {
  const char* names[3] = {"v_x", "v_y", "w_z"};
  const char* units[3] = {"m/s", "m/s", "rad/s"};
  std::string text;
  for (int c = 0; c < 3; ++c) {
    if (!tracking[c].commanded) continue;
    char item[64];
    std::snprintf(item, sizeof item, "%s%s up to %+.2f %s", text.empty() ? "" : ", ", names[c], tracking[c].peak, units[c]);
    text += item;
  }
  return text.empty() ? "standing still" : text;
}

void writeSummary(const WalkSummary& s, const std::string& path, const std::string& command, const std::string& error) {
  File f(path);
  const auto q = quote;
  const auto& st = s.stats;
  std::string tracking = "{";
  const char* names[3] = {"vx", "vy", "wz"};
  for (int c = 0; c < 3; ++c) {
    const ComponentTracking& t = s.tracking[c];
    char item[256];
    std::snprintf(item, sizeof item,
                  "%s\"%s\": {\"commanded\": %s, \"peak\": %.4f, \"hold_phase_s\": [%.3f, %.3f], \"rms_hold\": %.5f, "
                  "\"rms_walk\": %.5f}",
                  c ? ", " : "", names[c], t.commanded ? "true" : "false", t.peak, t.holdStart, t.holdEnd, t.rmsHold, t.rmsWalk);
    tracking += item;
  }
  tracking += "}";
  std::fprintf(f.get(),
               "{\n  \"mpc\": %s,\n  \"command\": %s,\n  \"error\": %s,\n  \"commanded\": %s,\n  \"tracking\": %s,\n"
               "  \"fell\": %s,\n  \"damping_reason\": %s,\n"
               "  \"walked_s\": %.4f,\n  \"distance_m\": %.4f,\n  \"hold_phase_s\": [%.3f, %.3f],\n"
               "  \"rms_forward_mps\": %.5f,\n  \"rms_lateral_mps\": %.5f,\n  \"rms_yaw_rate_radps\": %.5f,\n"
               "  \"oscillation_forward_mps\": %.5f,\n  \"oscillation_roll_rad\": %.5f,\n  \"oscillation_pitch_rad\": %.5f,\n"
               "  \"min_height_m\": %.4f,\n  \"peak_torque_Nm\": %.4f,\n  \"torque_p99_Nm\": %.4f,\n  \"peak_feed_forward_Nm\": %.4f,\n"
               "  \"slip_per_step_m\": %.6f,\n  \"friction_violation_applied_N\": %.5f,\n  \"friction_violation_planned_N\": %.3g,\n"
               "  \"kinematic_violation_planned_m2\": %.3g,\n  \"kinematic_violation_applied_m2\": %.3g,\n"
               "  \"solve_s\": {\"median\": %.6f, \"p99\": %.6f, \"max\": %.6f},\n"
               "  \"solve_model_s\": {\"median\": %.6f, \"p99\": %.6f},\n"
               "  \"plan_deviation_m\": %.4f,\n  \"plan_deviation_end_m\": %.4f,\n  \"wall_s\": %.3f,\n  \"real_time_factor\": %.3f,\n"
               "  \"mpc_updates\": %d,\n  \"fallbacks\": {\"primary_failures\": %d, \"late\": %d, \"injected\": %d, \"injected_backup\": %d, "
               "\"ddp\": %d, \"shifted\": %d, \"exhausted\": %d, \"skipped\": %d},\n  \"qp_failures\": %d\n}\n",
               q(s.mpc).c_str(), q(command).c_str(), error.empty() ? "null" : q(error).c_str(), q(s.commanded).c_str(),
               tracking.c_str(), s.fell ? "true" : "false",
               q(s.dampingReason).c_str(), s.walkedSeconds, s.distance, s.holdStart, s.holdEnd, s.rmsForward,
               s.rmsLateral, s.rmsYawRate, s.oscillationForward, s.oscillationRoll, s.oscillationPitch, s.minHeight,
               s.peakTorque, s.torqueP99, s.peakFeedForward, s.slipPerStep, s.frictionViolation, s.plannedFrictionViolation,
               s.plannedKinematicViolation, s.kinematicViolation, s.solveMedian, s.solveP99, s.solveMax, s.solveModelMedian, s.solveModelP99, s.planDeviation, s.planDeviationEnd, s.wallSeconds, s.realTimeFactor,
               st.mpcUpdates, st.primaryFailures, st.lateSolves, st.injectedFaults, st.injectedBackupFaults, st.ddpFallbacks, st.shiftedFallbacks,
               st.planExhausted, st.skippedUpdates, st.qpFailures);
}

const char* kLegs[4] = {"FL", "FR", "HL", "HR"};

void writeHeader(std::FILE* f) {
  std::fprintf(f, "t,walk_t,mode,ref_vx,ref_vy,ref_wz,est_vx,est_vy,est_wz,vx,vy,wz,x,y,z,roll,pitch,yaw,plan_age,qp");
  for (const char* leg : kLegs) std::fprintf(f, ",contact_%s", leg);
  for (const char* what : {"f_mpc", "f_wbc", "f_comp", "f_sim", "foot", "foot_target"}) {
    for (const char* leg : kLegs) {
      for (const char* axis : {"x", "y", "z"}) std::fprintf(f, ",%s_%s_%s", what, leg, axis);
    }
  }
  for (const char* what : {"q", "q_cmd", "tau", "tau_ff"}) {
    for (int j = 0; j < 12; ++j) std::fprintf(f, ",%s_%d", what, j);
  }
  std::fprintf(f, "\n");
}

}  // namespace

WalkSummary runWalk(const WalkConfig& config, const std::string& outDir, const std::string& command,
                    const std::function<void(const std::string&)>& progress, const std::atomic<bool>* stop) {
  config.validate();
  std::filesystem::create_directories(outDir);
  robot::config::save(config, outDir + "/config.yaml");
  const robot::Model model = robot::solo12::loadModel();
  ocp::VelocityProfile profile = config.profile();
  const double duration = config.duration > 0.0 ? config.duration : profile.duration();
  std::vector<Vector3> planned;  // offline: the plan's CoM position per node
  if (config.scenario == "offline") {
    const ocp::RobotConstants rc = ocp::RobotConstants::fromModel(model, robot::solo12::qInit());
    const ocp::CentroidalFormulation f(config.controller.ocp, rc, ocp::Variant::Footsteps);
    const ocp::IpoptSettings settings = ocp::offlineSettings(config.controller.ipopt);
    if (progress) progress("planning the whole '" + config.offlineScenario + "' scenario with Ipopt...");
    const ocp::OfflineTrajectory plan = ocp::planOffline(f, profile, ocp::parseGait(config.controller.gait), settings, rc.comHeight);
    ocp::writeTrajectory(plan, outDir + "/offline", command);
    if (!plan.plan.ok) throw std::runtime_error(std::string("the offline plan failed: ") + plan.plan.status);
    std::vector<ocp::VelocityProfile::Knot> knots;
    for (std::size_t k = 0; k < plan.plan.states.size(); k += 10) {
      const ocp::Vector12& x = plan.plan.states[k];
      const double c = std::cos(x[5]), sn = std::sin(x[5]);
      knots.push_back({k * plan.dt, c * x[6] + sn * x[7], -sn * x[6] + c * x[7], x[11]});
    }
    for (std::size_t k = 0; k < plan.plan.states.size(); ++k) planned.push_back(plan.plan.states[k].head<3>());
    profile = ocp::VelocityProfile(knots);
    if (progress) progress(std::string("offline plan: ") + plan.plan.status + " after " + std::to_string(plan.plan.iterations) +
                           " iterations; written to " + outDir + "/offline/");
  }
  sim::BulletSimulation simulation(model, config.sim);
  wbc::Controller controller(model, config.controller, profile);
  WalkSummary s;
  s.mpc = controller.mpcName();
  {
    const ocp::VelocityProfile commanded = config.profile();  // offline: the planned scenario's
    for (int c = 0; c < 3; ++c) s.tracking[c] = holdPhase(commanded, c, duration);
    s.commanded = describeCommand(s.tracking);
    int lead = 0;  // the first commanded component (v_x when none is: standing, the whole walk)
    while (lead < 2 && !s.tracking[lead].commanded) ++lead;
    if (!s.tracking[lead].commanded) lead = 0;
    s.holdStart = s.tracking[lead].holdStart, s.holdEnd = s.tracking[lead].holdEnd;
  }

  writeMetadata(outDir, command, s.mpc,
                {"config.yaml", "timeseries.csv", "mpc.csv", "summary.json", "velocities.svg", "top_view.svg", "replay.html"});
  if (!std::filesystem::exists(replayBundlePath())) {  // before anything runs, not after
    throw std::runtime_error("the replay page's script '" + replayBundlePath() + "' is missing (built from viewer/ with npm)");
  }
  File series(outDir + "/timeseries.csv");
  writeHeader(series.get());
  const double dt = config.sim.controlPeriod, mu = config.controller.ocp.mu;
  const long ticks = std::lround((config.controller.hold + duration) / dt);
  std::vector<double> t, vx, vy, wz, rvx, rvy, rwz, px, py, holdVx, holdRoll, holdPitch, tickTorque;
  // the top view's footholds at each touchdown of the plan (planned: the swing target of the tick
  // before; actual: where the foot is in Bullet), and the contact sequence (NaN: in swing)
  std::vector<double> plannedX, plannedY, actualX, actualY;
  std::array<std::vector<double>, 4> stance;
  ocp::Contacts lastContacts{};
  ocp::FootVectors lastTargets = ocp::constantFeet(NAN);
  std::array<double, 3> sumHold{}, sumWalk{};
  std::array<int, 3> nHold{};
  int walkSamples = 0;
  s.minHeight = 1e9;
  Vector3 lastPosition = Vector3::Zero(), walkStart = Vector3::Constant(std::nan(""));
  // foot slip: the contact point of each foot sphere (a radius below its centre) sliding while in contact
  robot::Data truth(model);
  const auto footIds = robot::solo12::footFrameIds(model);
  // the kinematic limit on Bullet's truth, as the OCP writes it (its shoulders about the MPC's state
  // point, the base-fixed point at the nominal CoM; the foot at the OCP's foothold height)
  const ocp::CentroidalFormulation ocpGeometry(config.controller.ocp,
                                               ocp::RobotConstants::fromModel(model, robot::solo12::qInit()),
                                               ocp::Variant::Nonlinear);
  const double dLim = config.controller.ocp.kinematicLimit;
  ocp::StateVector mpcState = ocp::StateVector::Zero(ocpGeometry.nx());
  double slip = 0.0;
  int stancePhases = 0;
  std::array<bool, 4> wasInContact{};
  ReplayRecorder replay(model, 0.02);
  const long replayStride = std::max(1L, std::lround(replay.frameSeconds() / dt));
  std::string error;
  const auto wall0 = std::chrono::steady_clock::now();
  try {
    for (long k = 0; k < ticks; ++k) {
      if (stop && stop->load()) {
        throw std::runtime_error("interrupted at t = " + std::to_string(static_cast<double>(k) * dt) + " s");
      }
      controller.step(simulation);
      const wbc::TickRecord& r = controller.record();
      const sim::GroundTruth& gt = simulation.groundTruth();
      const Eigen::Quaterniond quat(gt.q[6], gt.q[3], gt.q[4], gt.q[5]);
      const Matrix3 R = quat.toRotationMatrix();
      const Vector3 v = headingVelocity(R, R * gt.v.head<3>(), R * gt.v.segment<3>(3));
      const Matrix3 Re = r.estimate.orientation.toRotationMatrix();
      const Vector3 ve = headingVelocity(Re, r.estimate.linearVelocityWorld, Re * r.estimate.angularVelocity);
      const Vector3 rpy = robot::rpyFromRotation(R);
      const Vector3 position = gt.q.head<3>();
      if (k % replayStride == 0) {
        replay.addFrame(r.time, r.walkTime, gt.q, gt.footForces, {r.reference.vx, r.reference.vy, r.reference.wz});
      }
      std::FILE* f = series.get();
      std::fprintf(f, "%.4f,%.4f,%s,%.4f,%.4f,%.4f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%d,%s",
                   r.time, r.walkTime, wbc::toString(r.mode), r.reference.vx, r.reference.vy, r.reference.wz, ve.x(),
                   ve.y(), ve.z(), v.x(), v.y(), v.z(), position.x(), position.y(), position.z(), rpy.x(), rpy.y(), rpy.z(),
                   r.planAge, r.mode == wbc::Mode::Walk ? wbc::toString(r.qpStatus) : "");
      for (bool c : r.contacts) std::fprintf(f, ",%d", c ? 1 : 0);
      for (const auto* forces : {&r.mpcForces, &r.forces, &r.compensation, &gt.footForces, &r.feet, &r.feetTarget}) {
        for (const Vector3& fi : *forces) {
          for (int a = 0; a < 3; ++a) std::isfinite(fi[a]) ? std::fprintf(f, ",%.4f", fi[a]) : std::fprintf(f, ",");
        }
      }
      const robot::JointVector qMeasured = r.estimate.q.tail<12>();
      for (const robot::JointVector* j : {&qMeasured, &r.command.q, &gt.torques, &r.command.tau}) {
        for (int i = 0; i < 12; ++i) std::fprintf(f, ",%.5f", (*j)[i]);
      }
      std::fprintf(f, "\n");

      // metrics while walking
      if (r.walkTime >= 0.0) {
        if (k > 0) s.distance += (position - lastPosition).head<2>().norm();
        s.walkedSeconds = r.walkTime + dt;
        s.minHeight = std::min(s.minHeight, position.z());
        if (r.mode == wbc::Mode::Walk) s.peakFeedForward = std::max(s.peakFeedForward, r.command.tau.cwiseAbs().maxCoeff());
        s.peakTorque = std::max(s.peakTorque, gt.torques.cwiseAbs().maxCoeff());
        tickTorque.push_back(gt.torques.cwiseAbs().maxCoeff());
        for (int i = 0; i < 4; ++i) {
          const Vector3& fi = gt.footForces[i];
          if (fi.z() <= 0.0) continue;
          s.frictionViolation =
              std::max({s.frictionViolation, std::abs(fi.x()) - mu * fi.z(), std::abs(fi.y()) - mu * fi.z()});
        }
        robot::forwardKinematics(model, truth, gt.q, gt.v);
        mpcState.head<3>() = position + R * ocpGeometry.robot().comInBase;
        mpcState[5] = rpy.z();
        for (int i = 0; i < 4; ++i) {
          if (gt.footContact[i]) {
            Vector3 foot = truth.oMf[footIds[i]].p;
            foot.z() = config.controller.ocp.footholdHeight;
            const double excess = (ocpGeometry.shoulder(i, mpcState) - foot).squaredNorm() - dLim * dLim;
            s.kinematicViolation = std::max(s.kinematicViolation, excess);
            const robot::Motion m = robot::frameVelocity(model, truth, footIds[i], robot::ReferenceFrame::LOCAL_WORLD_ALIGNED);
            const Vector3 contactPoint = m.v + m.w.cross(Vector3(0, 0, -robot::solo12::kFootRadius));
            slip += contactPoint.head<2>().norm() * dt;
            if (!wasInContact[i]) ++stancePhases;
          }
          wasInContact[i] = gt.footContact[i];
        }
        if (!planned.empty()) {
          const std::size_t node = std::min(planned.size() - 1, static_cast<std::size_t>(std::lround(r.walkTime / 0.02)));
          if (walkStart.hasNaN()) walkStart = position;
          const double d = ((position - walkStart) - (planned[node] - planned[0])).head<2>().norm();
          s.planDeviation = std::max(s.planDeviation, d);
          s.planDeviationEnd = d;
        }
        for (int i = 0; i < 4; ++i) {
          if (r.contacts[i] && !lastContacts[i] && std::isfinite(lastTargets[i].x())) {
            plannedX.push_back(lastTargets[i].x()), plannedY.push_back(lastTargets[i].y());
            const Vector3& foot = truth.oMf[footIds[i]].p;
            actualX.push_back(foot.x()), actualY.push_back(foot.y());
            replay.addFoothold(lastTargets[i], foot);
          }
        }
        lastContacts = r.contacts, lastTargets = r.feetTarget;
        if (k % 10 == 0) {
          for (int i = 0; i < 4; ++i) stance[i].push_back(r.contacts[i] ? 3.0 - i : NAN);
          t.push_back(r.walkTime), vx.push_back(v.x()), vy.push_back(v.y()), wz.push_back(v.z());
          rvx.push_back(r.reference.vx), rvy.push_back(r.reference.vy), rwz.push_back(r.reference.wz);
          px.push_back(position.x()), py.push_back(position.y());
        }
        const Vector3 trackingError = v - Vector3(r.reference.vx, r.reference.vy, r.reference.wz);
        ++walkSamples;
        for (int c = 0; c < 3; ++c) {
          sumWalk[c] += trackingError[c] * trackingError[c];
          if (r.walkTime >= s.tracking[c].holdStart && r.walkTime < s.tracking[c].holdEnd) {
            sumHold[c] += trackingError[c] * trackingError[c];
            ++nHold[c];
          }
        }
        if (r.walkTime >= s.holdStart && r.walkTime < s.holdEnd) {
          holdVx.push_back(v.x()), holdRoll.push_back(rpy.x()), holdPitch.push_back(rpy.y());
        }
      }
      lastPosition = position;
      if (position.z() < 0.1 || std::abs(rpy.x()) > 0.8 || std::abs(rpy.y()) > 0.8 || r.mode == wbc::Mode::Damping) {
        s.fell = true;
        if (progress) progress("fell at t = " + std::to_string(r.time) + " s (" + wbc::toString(r.mode) + ")");
        break;
      }
      if (progress && (k + 1) % std::lround(1.0 / dt) == 0) {
        series.flush();
        char line[200];
        std::snprintf(line, sizeof line, "t = %5.2f s  vx = %+.3f (ref %+.3f) m/s  wz = %+.3f (ref %+.3f) rad/s  z = %.3f m  %s",
                      r.walkTime, v.x(), r.reference.vx, v.z(), r.reference.wz, position.z(), wbc::toString(r.mode));
        progress(line);
      }
    }
  } catch (const std::exception& e) {
    error = e.what();
  }
  s.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  s.realTimeFactor = (s.walkedSeconds + config.controller.hold) / std::max(1e-9, s.wallSeconds);
  s.stats = controller.stats();
  s.dampingReason = s.stats.dampingReason;
  for (int c = 0; c < 3; ++c) {
    if (nHold[c] > 0) s.tracking[c].rmsHold = std::sqrt(sumHold[c] / nHold[c]);
    if (walkSamples > 0) s.tracking[c].rmsWalk = std::sqrt(sumWalk[c] / walkSamples);
  }
  s.rmsForward = s.tracking[0].rmsHold, s.rmsLateral = s.tracking[1].rmsHold, s.rmsYawRate = s.tracking[2].rmsHold;
  if (!holdVx.empty()) {
    auto half = [](const std::vector<double>& x) {
      const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
      return 0.5 * (*hi - *lo);
    };
    s.oscillationForward = half(holdVx), s.oscillationRoll = half(holdRoll), s.oscillationPitch = half(holdPitch);
  }
  if (s.minHeight > 1e8) s.minHeight = 0.0;
  s.torqueP99 = percentile(tickTorque, 0.99);
  s.slipPerStep = stancePhases > 0 ? slip / stancePhases : 0.0;

  // the solver log
  std::vector<double> solve, solveModel;
  writeMpcLog(controller.mpcLog(), outDir + "/mpc.csv");
  for (const wbc::MpcRecord& m : controller.mpcLog()) {
    if (!m.injected) solve.push_back(m.primarySeconds), solveModel.push_back(m.primaryModelSeconds);
    if (m.source == wbc::PlanSource::Primary) {  // the primary solver's own plans (a fallback plan is the DDP's)
      s.plannedFrictionViolation = std::max(s.plannedFrictionViolation, m.frictionViolation);
      s.plannedKinematicViolation = std::max(s.plannedKinematicViolation, m.kinematicViolation);
    }
  }
  s.solveMedian = percentile(solve, 0.5), s.solveP99 = percentile(solve, 0.99);
  s.solveMax = solve.empty() ? 0.0 : *std::max_element(solve.begin(), solve.end());
  s.solveModelMedian = percentile(solveModel, 0.5), s.solveModelP99 = percentile(solveModel, 0.99);
  series.flush();
  writeSummary(s, outDir + "/summary.json", command, error);

  SvgFigure velocities;
  const std::string title = config.scenario + ", " + s.mpc + (s.fell ? " (fell)" : "");
  auto panel = [&](const char* name, const char* unit, const std::vector<double>& y, const std::vector<double>& ref) {
    auto& p = velocities.addPanel(std::string(name) + " — " + title, "walking time (s)", unit);
    p.series.push_back({"Bullet (ground truth)", "#1f77b4", t, y});
    p.series.push_back({"reference", "#d62728", t, ref, true});
  };
  panel("forward velocity", "m/s", vx, rvx);
  panel("lateral velocity", "m/s", vy, rvy);
  panel("yaw rate", "rad/s", wz, rwz);
  velocities.write(outDir + "/velocities.svg");
  SvgFigure top(900, 380);
  auto& p = top.addPanel("top view — " + title, "x (m)", "y (m)");
  p.equalAspect = true;
  p.series.push_back({"base", "#1f77b4", px, py});
  if (!planned.empty() && !walkStart.hasNaN()) {  // the offline plan's CoM path, from the same start
    SvgFigure::Series plan{"offline plan (CoM)", "#d62728", {}, {}, true};
    for (const Vector3& c : planned) plan.x.push_back(walkStart.x() + c.x() - planned[0].x()), plan.y.push_back(walkStart.y() + c.y() - planned[0].y());
    p.series.push_back(plan);
  }
  p.series.push_back({"footholds planned", "#2ca02c", plannedX, plannedY, false, true});
  p.series.push_back({"footholds (Bullet)", "#000000", actualX, actualY, false, true});
  auto& gaitPanel = top.addPanel("contact sequence (a line: in stance)", "walking time (s)", "leg: 3 FL, 2 FR, 1 HL, 0 HR");
  gaitPanel.height = 220;
  const char* colors[4] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728"};
  for (int i = 0; i < 4; ++i) gaitPanel.series.push_back({kLegs[i], colors[i], t, stance[i]});
  top.write(outDir + "/top_view.svg");
  replay.write(outDir + "/replay.html", title);
  if (!error.empty()) throw std::runtime_error(error + " (the run folder " + outDir + " holds what was written)");
  return s;
}

std::map<std::string, std::vector<double>> readTimeseries(const std::string& path, const std::vector<std::string>& columns,
                                                          int stride) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot read '" + path + "'");
  std::string line;
  std::getline(f, line);
  std::vector<std::string> header;
  for (std::stringstream ss(line); std::getline(ss, line, ',');) header.push_back(line);
  const std::vector<std::string>& wanted = columns.empty() ? header : columns;
  std::vector<std::size_t> index;
  for (const std::string& c : wanted) {
    const auto it = std::find(header.begin(), header.end(), c);
    if (it == header.end()) throw std::runtime_error(path + ": no column '" + c + "'");
    index.push_back(static_cast<std::size_t>(it - header.begin()));
  }
  std::map<std::string, std::vector<double>> out;
  std::vector<std::vector<double>*> target;
  for (const std::string& c : wanted) target.push_back(&out[c]);
  std::vector<std::string> cells;
  for (long row = 0; std::getline(f, line); ++row) {
    if (row % stride) continue;
    cells.clear();
    std::size_t start = 0;
    for (;;) {  // every cell, the empty ones (and a trailing one) included
      const std::size_t end = line.find(',', start);
      cells.push_back(line.substr(start, end == std::string::npos ? std::string::npos : end - start));
      if (end == std::string::npos) break;
      start = end + 1;
    }
    for (std::size_t c = 0; c < wanted.size(); ++c) {
      const std::string& cell = index[c] < cells.size() ? cells[index[c]] : std::string();
      target[c]->push_back(cell.empty() ? std::numeric_limits<double>::quiet_NaN() : std::atof(cell.c_str()));
    }
  }
  return out;
}

}  // namespace experiments
