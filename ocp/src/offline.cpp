#include "ocp/offline.hpp"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iomanip>

#include "centroidal_nlp.hpp"
#include "ipopt_common.hpp"

namespace ocp {

OfflineTrajectory planOffline(const CentroidalFormulation& f, const VelocityProfile& profile, GaitType gaitType,
                              const IpoptSettings& settings, double height) {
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
  h.nodes.resize(N + 1);
  h.touchdown.resize(N + 1);
  for (int k = 0; k <= N; ++k) {
    h.nodes[k] = f.makeNode(gait.at(k), h.footholds[k], h.xref[k]);
    Contacts td{};
    for (int i = 0; k > 0 && i < kFeet; ++i) td[i] = gait.at(k)[i] && !gait.at(k - 1)[i];
    h.touchdown[k] = td;
  }
  Ipopt::SmartPtr<CentroidalNlp> nlp = new CentroidalNlp(f);
  nlp->setup(h.xref[0], h, feet);
  // the cold start: the reference, m g / n_c, the heuristic footholds
  const double weight = f.robot().mass * f.robot().gravity;
  for (int k = 0; k <= N; ++k) {
    if (nlp->varX(k) >= 0) std::copy(h.xref[k].data(), h.xref[k].data() + 12, nlp->x.begin() + nlp->varX(k));
    for (int i = 0; i < kFeet; ++i) {
      if (nlp->varFoothold(k, i) >= 0) {
        nlp->x[nlp->varFoothold(k, i)] = h.footholds[k][i].x();
        nlp->x[nlp->varFoothold(k, i) + 1] = h.footholds[k][i].y();
      }
    }
    if (k < N) {
      const int nc = stanceCount(h.nodes[k].contacts);
      for (int j = 0; j < nc; ++j) nlp->x[nlp->varU(k) + 3 * j + 2] = weight / nc;
    }
  }
  OfflineTrajectory t;
  {
    const std::lock_guard<std::mutex> lock(ipoptMutex());
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = new Ipopt::IpoptApplication(false);
    for (const auto& [name, value] : settings.options) setOption(*app->Options(), name, value);
    if (app->Initialize("") != Ipopt::Solve_Succeeded) throw std::runtime_error("Ipopt: Initialize failed");
    if (settings.deadline > 0.0) {
      nlp->deadline = std::chrono::steady_clock::now() +
                      std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(settings.deadline));
    }
    const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(nlp)));
    t.ok = status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level;
    t.status = statusName(status, nlp->deadlineHit);
  }
  t.iterations = nlp->iterations;
  t.cost = nlp->objective;
  t.dt = c.dt;
  t.reference = h.xref;
  t.states.resize(N + 1);
  t.footholds.resize(N + 1);
  t.contacts.resize(N + 1);
  t.forces.resize(N);
  for (int k = 0; k <= N; ++k) {
    t.states[k] = nlp->stateAt(nlp->x.data(), k);
    t.contacts[k] = h.nodes[k].contacts;
    for (int i = 0; i < kFeet; ++i) t.footholds[k][i] = nlp->footholdAt(nlp->x.data(), k, i);
    if (k < N) {
      for (int i = 0; i < kFeet; ++i) t.forces[k][i] = nlp->forceAt(nlp->x.data(), k, i);
    }
  }
  t.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return t;
}

void writeTrajectory(const OfflineTrajectory& t, const std::string& directory, const std::string& command) {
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
  for (std::size_t k = 0; k < t.states.size(); ++k) {
    csv << k * t.dt;
    for (int i = 0; i < kFeet; ++i) csv << "," << int(t.contacts[k][i]);
    for (int j = 0; j < 12; ++j) csv << "," << t.states[k][j];
    for (int j = 0; j < 12; ++j) csv << "," << t.reference[k][j];
    for (int i = 0; i < kFeet; ++i) {
      const Vector3 f = k < t.forces.size() ? t.forces[k][i] : Vector3::Zero();
      csv << "," << f.x() << "," << f.y() << "," << f.z();
    }
    for (int i = 0; i < kFeet; ++i) csv << "," << t.footholds[k][i].x() << "," << t.footholds[k][i].y() << "," << t.footholds[k][i].z();
    csv << "\n";
  }
  std::ofstream json(directory + "/metadata.json");
  if (!json) throw std::runtime_error(directory + "/metadata.json: cannot write");
  auto escape = [](const std::string& s) {
    std::string out;
    for (char ch : s) out += (ch == '"' || ch == '\\') ? std::string("\\") + ch : std::string(1, ch);
    return out;
  };
  json << "{\n  \"status\": \"" << escape(t.status) << "\",\n  \"ok\": " << (t.ok ? "true" : "false")
       << ",\n  \"nodes\": " << t.states.size() - 1 << ",\n  \"dt\": " << t.dt << ",\n  \"iterations\": " << t.iterations
       << ",\n  \"solve_seconds\": " << t.seconds << ",\n  \"cost\": " << std::setprecision(12) << t.cost
       << ",\n  \"columns\": \"see the header row of trajectory.csv (SI units, MPC/world frame)\",\n  \"command\": \""
       << escape(command) << "\"\n}\n";
}

}  // namespace ocp
