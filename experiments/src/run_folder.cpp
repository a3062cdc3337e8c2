#include "run_folder.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <stdexcept>

namespace experiments::detail {

File::File(const std::string& path) : f_(std::fopen(path.c_str(), "w")) {
  if (!f_) throw std::runtime_error("cannot write '" + path + "'");
}

File::~File() { std::fclose(f_); }

robot::Vector3 headingVelocity(const robot::Matrix3& R, const robot::Vector3& vWorld, const robot::Vector3& wWorld) {
  const double yaw = std::atan2(R(1, 0), R(0, 0)), c = std::cos(yaw), s = std::sin(yaw);
  return {c * vWorld.x() + s * vWorld.y(), -s * vWorld.x() + c * vWorld.y(), wWorld.z()};
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = p * static_cast<double>(v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(pos);
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? (1.0 - f) * v[i] + f * v[i + 1] : v[i];
}

std::string quote(const std::string& text) {
  std::string o = "\"";
  for (char c : text) o += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
  return o + "\"";
}

void writeMetadata(const std::string& outDir, const std::string& command, const std::string& mpc,
                   const std::vector<std::string>& files) {
  File meta(outDir + "/metadata.json");
  const std::time_t now = std::time(nullptr);
  char date[32];
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  std::string list;
  for (const std::string& f : files) list += (list.empty() ? "" : ", ") + quote(f);
  std::fprintf(meta.get(),
               "{\n  \"tool\": \"solo12_control\",\n  \"version\": \"%s\",\n  \"date\": \"%s\",\n  \"command\": %s,\n"
               "  \"mpc\": %s,\n  \"files\": [%s]\n}\n",
               SOLO_VERSION, date, quote(command).c_str(), quote(mpc).c_str(), list.c_str());
}

void writeMpcLog(const std::vector<wbc::MpcRecord>& log, const std::string& path) {
  File mpc(path);
  std::fprintf(mpc.get(), "t,available_t,source,primary_status,primary_ok,late,injected,iterations,primary_model_s,"
                          "backup_model_s,primary_wall_s,backup_wall_s,backup_injected,friction_violation_N,kinematic_violation_m2,"
                          "primary_iterations,primary_start\n");
  for (const wbc::MpcRecord& m : log) {
    std::fprintf(mpc.get(), "%.3f,%.3f,%s,%s,%d,%d,%d,%d,%.6f,%.6f,%.6f,%.6f,%d,%.4g,%.4g,%d,%s\n", m.time, m.available,
                 wbc::toString(m.source), m.primaryStatus, m.primaryOk, m.primaryLate, m.injected, m.iterations,
                 m.primaryModelSeconds, m.backupModelSeconds, m.primarySeconds, m.backupSeconds, m.backupInjected,
                 m.frictionViolation, m.kinematicViolation, m.primaryIterations, m.primaryStart);
  }
}

SolveStats solveStats(const std::vector<wbc::MpcRecord>& log) {
  SolveStats s;
  std::vector<double> wall, model;
  for (const wbc::MpcRecord& m : log) {
    if (!m.injected) wall.push_back(m.primarySeconds), model.push_back(m.primaryModelSeconds);
    if (m.source == wbc::PlanSource::Primary) {
      s.plannedFriction = std::max(s.plannedFriction, m.frictionViolation);
      s.plannedKinematic = std::max(s.plannedKinematic, m.kinematicViolation);
    }
  }
  s.median = percentile(wall, 0.5), s.p99 = percentile(wall, 0.99);
  s.max = wall.empty() ? 0.0 : *std::max_element(wall.begin(), wall.end());
  s.modelMedian = percentile(model, 0.5), s.modelP99 = percentile(model, 0.99);
  return s;
}

std::string trackingJson(const std::array<ComponentTracking, 3>& tracking) {
  std::string json = "{";
  const char* names[3] = {"vx", "vy", "wz"};
  for (int c = 0; c < 3; ++c) {
    const ComponentTracking& t = tracking[c];
    char item[256];
    std::snprintf(item, sizeof item,
                  "%s\"%s\": {\"commanded\": %s, \"peak\": %.4f, \"hold_phase_s\": [%.3f, %.3f], \"rms_hold\": %.5f, "
                  "\"rms_walk\": %.5f}",
                  c ? ", " : "", names[c], t.commanded ? "true" : "false", t.peak, t.holdStart, t.holdEnd, t.rmsHold, t.rmsWalk);
    json += item;
  }
  return json + "}";
}

std::string fallbacksJson(const wbc::ControllerStats& st) {
  char json[512];
  std::snprintf(json, sizeof json,
                "{\"primary_failures\": %d, \"late\": %d, \"injected\": %d, \"injected_backup\": %d, \"ddp\": %d, "
                "\"shifted\": %d, \"exhausted\": %d, \"skipped\": %d, \"first_plan_ticks\": %d}",
                st.primaryFailures, st.lateSolves, st.injectedFaults, st.injectedBackupFaults, st.ddpFallbacks,
                st.shiftedFallbacks, st.planExhausted, st.skippedUpdates, st.firstPlanTicks);
  return json;
}

}  // namespace experiments::detail
