#include "ocp/offline.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iterator>
#include <limits>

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

namespace {

// trajectory.csv's header: t, contacts, state, reference, forces, footholds
std::string trajectoryHeader() {
  const char* legs[] = {"FL", "FR", "HL", "HR"};
  const char* stateNames[] = {"x", "y", "z", "roll", "pitch", "yaw", "vx", "vy", "vz", "wx", "wy", "wz"};
  std::string h = "t";
  for (const char* l : legs) h += std::string(",contact_") + l;
  for (const char* s : stateNames) h += std::string(",") + s;
  for (const char* s : stateNames) h += std::string(",ref_") + s;
  for (const char* l : legs) h += std::string(",f") + l + "_x,f" + l + "_y,f" + l + "_z";
  for (const char* l : legs) h += std::string(",r") + l + "_x,r" + l + "_y,r" + l + "_z";
  return h;
}

}  // namespace

void writeTrajectory(const OfflineTrajectory& t, const std::string& directory, const std::string& command) {
  const MpcSolution& p = t.plan;
  std::filesystem::create_directories(directory);
  std::ofstream csv(directory + "/trajectory.csv");
  if (!csv) throw std::runtime_error(directory + "/trajectory.csv: cannot write");
  csv << trajectoryHeader() << "\n" << std::setprecision(std::numeric_limits<double>::max_digits10);  // lossless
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

OfflineTrajectory readTrajectory(const std::string& csvPath) {
  std::ifstream csv(csvPath);
  if (!csv) throw std::runtime_error(csvPath + ": cannot read the trajectory file");
  std::string line;
  if (!std::getline(csv, line) || line != trajectoryHeader()) {
    throw std::runtime_error(csvPath + ":1: not a trajectory.csv of solo12_offline_trajectory (its header differs)");
  }
  constexpr int kColumns = 1 + kFeet + 12 + 12 + 3 * kFeet + 3 * kFeet;
  OfflineTrajectory t;
  MpcSolution& p = t.plan;
  std::vector<double> times;
  for (int row = 2; std::getline(csv, line); ++row) {
    const std::string where = csvPath + ":" + std::to_string(row) + ": ";
    std::vector<double> v;
    std::size_t start = 0;
    for (;;) {
      const std::size_t end = line.find(',', start);
      const std::string cell = line.substr(start, end == std::string::npos ? std::string::npos : end - start);
      std::size_t used = 0;
      double x = 0.0;
      try {
        x = std::stod(cell, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != cell.size() || !std::isfinite(x)) throw std::runtime_error(where + "'" + cell + "' is not a number");
      v.push_back(x);
      if (end == std::string::npos) break;
      start = end + 1;
    }
    if (static_cast<int>(v.size()) != kColumns) {
      throw std::runtime_error(where + std::to_string(v.size()) + " columns, the header has " + std::to_string(kColumns));
    }
    int c = 0;
    times.push_back(v[c++]);
    Contacts contacts{};
    for (int i = 0; i < kFeet; ++i) contacts[i] = v[c++] != 0.0;
    Vector12 x, ref;
    for (int j = 0; j < 12; ++j) x[j] = v[c++];
    for (int j = 0; j < 12; ++j) ref[j] = v[c++];
    FootVectors forces, footholds;
    for (int i = 0; i < kFeet; ++i, c += 3) forces[i] = Vector3(v[c], v[c + 1], v[c + 2]);
    for (int i = 0; i < kFeet; ++i, c += 3) footholds[i] = Vector3(v[c], v[c + 1], v[c + 2]);
    p.contacts.push_back(contacts);
    p.states.push_back(x);
    p.reference.push_back(ref);
    p.forceTrajectory.push_back(forces);
    p.footholds.push_back(footholds);
  }
  if (times.size() < 2) throw std::runtime_error(csvPath + ": a trajectory needs at least two rows");
  t.dt = times[1] - times[0];
  for (std::size_t k = 1; k < times.size(); ++k) {
    if (!(t.dt > 0.0) || std::abs(times[k] - times[k - 1] - t.dt) > 1e-9 * t.dt) {
      throw std::runtime_error(csvPath + ":" + std::to_string(k + 2) + ": t = " + std::to_string(times[k]) +
                               " breaks the constant node spacing " + std::to_string(t.dt) + " s");
    }
  }
  p.forceTrajectory.pop_back();  // forces of nodes 0..N-1 (the last row's are zero)
  if (!p.forceTrajectory.empty()) p.forces = p.forceTrajectory.front();
  // the plan's own verdict, when its metadata.json is beside it: a failed plan is not walked
  std::ifstream meta(std::filesystem::path(csvPath).parent_path() / "metadata.json");
  const std::string metadata((std::istreambuf_iterator<char>(meta)), std::istreambuf_iterator<char>());
  if (metadata.find("\"ok\": false") != std::string::npos) {
    throw std::runtime_error(csvPath + ": its metadata.json says the plan failed (\"ok\": false): not a plan to walk");
  }
  p.ok = true;
  p.status = "read from file";
  return t;
}

}  // namespace ocp
