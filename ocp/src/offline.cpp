#include "ocp/offline.hpp"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iomanip>

#include "centroidal_nlp.hpp"
#include "ipopt_common.hpp"

namespace ocp {

IpoptSettings offlineSettings(IpoptSettings base) {
  base.deadline = base.coldDeadline = 0.0;
  base.options["max_iter"] = "500";
  return base;
}

OfflineTrajectory planOffline(const CentroidalFormulation& f, const VelocityProfile& profile, GaitType gaitType,
                              const IpoptSettings& settings, double height) {
  settings.validate();
  const auto start = std::chrono::steady_clock::now();
  const OcpConfig& c = f.config();
  const int N = static_cast<int>(std::lround(profile.duration() / c.dt));
  GaitSchedule gait(gaitType);
  Horizon h;
  planReference(profile, Vector3(0.0, 0.0, height), 0.0, height, c.dt, N, h.xref);
  FootVectors feet = zeroFeet();
  for (int i = 0; i < kFeet; ++i) {
    feet[i] = Vector3(f.robot().shoulders[i].x(), f.robot().shoulders[i].y(), c.footholdHeight);
  }
  planFootholds(c, f.robot(), gait, h.xref, feet, Vector3::Zero(), {}, height, h.footholds, true);
  completeHorizon(f, gait, h);
  Ipopt::SmartPtr<CentroidalNlp> nlp = new CentroidalNlp(f, settings);
  nlp->setup(h.xref[0], h, feet);
  nlp->coldStart(h);
  OfflineTrajectory t;
  t.dt = c.dt;
  MpcSolution& plan = t.plan;
  {
    const auto lock = solverLock(settings);
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = new Ipopt::IpoptApplication(false);
    setOptions(*app->Options(), settings.options);
    if (app->Initialize("") != Ipopt::Solve_Succeeded) throw std::runtime_error("Ipopt: Initialize failed");
    setOptions(*app->Options(), settings.coldOptions);  // our starting point and duals, as the MPC's cold starts
    const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(nlp)));
    plan.ok = status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level;
    plan.status = statusName(status, nlp->deadlineHit);
  }
  plan.iterations = nlp->iterations;
  plan.cost = nlp->ocpCost();
  nlp->readSolution(h, plan);
  plan.solveSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return t;
}

void writeTrajectory(const OfflineTrajectory& t, const std::string& directory, const std::string& command) {
  const MpcSolution& p = t.plan;
  std::filesystem::create_directories(directory);
  const char* legs[] = {"FL", "FR", "HL", "HR"};
  const char* stateNames[] = {"x", "y", "z", "roll", "pitch", "yaw", "vx", "vy", "vz", "wx", "wy", "wz"};
  std::ofstream csv(directory + "/trajectory.csv");
  if (!csv) throw std::runtime_error(directory + "/trajectory.csv: cannot write");
  csv << "t";
  for (const char* l : legs) csv << ",contact_" << l;
  for (const char* s : stateNames) csv << "," << s;
  for (const char* s : stateNames) csv << ",ref_" << s;
  for (const char* l : legs) csv << ",f" << l << "_x,f" << l << "_y,f" << l << "_z";
  for (const char* l : legs) csv << ",r" << l << "_x,r" << l << "_y,r" << l << "_z";
  csv << "\n" << std::setprecision(10);
  for (std::size_t k = 0; k < p.states.size(); ++k) {
    csv << k * t.dt;
    for (int i = 0; i < kFeet; ++i) csv << "," << int(p.contacts[k][i]);
    for (int j = 0; j < 12; ++j) csv << "," << p.states[k][j];
    for (int j = 0; j < 12; ++j) csv << "," << p.reference[k][j];
    for (int i = 0; i < kFeet; ++i) {
      const Vector3 f = k < p.forceTrajectory.size() ? p.forceTrajectory[k][i] : Vector3::Zero();
      csv << "," << f.x() << "," << f.y() << "," << f.z();
    }
    for (int i = 0; i < kFeet; ++i) csv << "," << p.footholds[k][i].x() << "," << p.footholds[k][i].y() << "," << p.footholds[k][i].z();
    csv << "\n";
  }
  std::ofstream json(directory + "/metadata.json");
  if (!json) throw std::runtime_error(directory + "/metadata.json: cannot write");
  auto escape = [](const std::string& s) {
    std::string out;
    for (char ch : s) out += (ch == '"' || ch == '\\') ? std::string("\\") + ch : std::string(1, ch);
    return out;
  };
  json << "{\n  \"status\": \"" << escape(p.status) << "\",\n  \"ok\": " << (p.ok ? "true" : "false")
       << ",\n  \"nodes\": " << p.states.size() - 1 << ",\n  \"dt\": " << t.dt << ",\n  \"iterations\": " << p.iterations
       << ",\n  \"solve_seconds\": " << p.solveSeconds << ",\n  \"cost\": " << std::setprecision(12) << p.cost
       << ",\n  \"columns\": \"see the header row of trajectory.csv (SI units, MPC/world frame)\",\n  \"command\": \""
       << escape(command) << "\"\n}\n";
}

}  // namespace ocp
