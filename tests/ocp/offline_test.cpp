#include "ocp/offline.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "support/ocp_fixture.hpp"

using namespace ocp;

TEST(Offline, AWholeScenarioIsPlannedOnceWithHardConstraintsAndWrittenOut) {
  const CentroidalFormulation f(OcpConfig{}, soloConstants(), Variant::Footsteps);
  // 4 s: standing up to 0.5 m/s and back
  const VelocityProfile profile({{0.0, 0.0, 0.0, 0.0}, {1.5, 0.5, 0.0, 0.3}, {3.0, 0.0, 0.0, 0.0}});
  const OfflineTrajectory t = planOffline(f, profile, GaitType::Trot, offlineSettings(), soloComHeight());
  const MpcSolution& p = t.plan;
  ASSERT_TRUE(p.ok) << p.status;
  const int N = 200;
  ASSERT_EQ(static_cast<int>(p.states.size()), N + 1);
  // the hard constraints hold everywhere; the plan follows the reference
  EXPECT_LE(frictionViolation(f, p), 1e-6);
  EXPECT_LE(kinematicViolation(f, p), 1e-6);
  double worst = 0.0;
  for (int k = 0; k <= N; ++k) worst = std::max(worst, std::abs(p.states[k][6] - p.reference[k][6]));
  EXPECT_LT(worst, 0.1);
  std::printf("offline, %d nodes: %s in %d iterations, %.3f s; worst vx tracking error %.3f m/s\n", N, p.status,
              p.iterations, p.solveSeconds, worst);
  // the files a person (or the closed loop) reads back
  const std::string dir = ::testing::TempDir() + "/offline_plan";
  writeTrajectory(t, dir, "offline_test");
  std::ifstream csv(dir + "/trajectory.csv");
  std::string header, line;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("t,contact_FL,contact_FR,contact_HL,contact_HR,x,y,z", 0), 0u);
  int rows = 0;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, N + 1);
  std::ifstream json(dir + "/metadata.json");
  const std::string meta((std::istreambuf_iterator<char>(json)), std::istreambuf_iterator<char>());
  EXPECT_NE(meta.find("\"ok\": true"), std::string::npos);
  EXPECT_NE(meta.find("\"nodes\": 200"), std::string::npos);
  // read back (what solo12_walk --offline-plan walks): lossless
  const OfflineTrajectory back = readTrajectory(dir + "/trajectory.csv");
  EXPECT_TRUE(back.plan.ok);
  EXPECT_NEAR(back.dt, t.dt, 1e-12);
  ASSERT_EQ(back.plan.states.size(), p.states.size());
  ASSERT_EQ(back.plan.forceTrajectory.size(), p.forceTrajectory.size());
  for (std::size_t k = 0; k < p.states.size(); ++k) {
    EXPECT_EQ(back.plan.states[k], p.states[k]) << k;
    EXPECT_EQ(back.plan.contacts[k], p.contacts[k]) << k;
    for (int i = 0; i < kFeet; ++i) {
      EXPECT_EQ(back.plan.footholds[k][i], p.footholds[k][i]) << k;
      if (k < p.forceTrajectory.size()) {
        EXPECT_EQ(back.plan.forceTrajectory[k][i], p.forceTrajectory[k][i]) << k;
      }
    }
  }
  std::filesystem::remove_all(dir);
}

// A file that is not a trajectory is an error naming the file, the line and the problem.
TEST(Offline, ABadTrajectoryFileIsAnErrorNamingItsLine) {
  const std::string dir = ::testing::TempDir() + "/offline_bad";
  std::filesystem::create_directories(dir);
  const auto error = [&](const std::string& text) {
    std::ofstream(dir + "/trajectory.csv") << text;
    try {
      readTrajectory(dir + "/trajectory.csv");
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error("t,x\n0,1\n").find("trajectory.csv:1: not a trajectory.csv"), std::string::npos);
  OfflineTrajectory t;
  t.dt = 0.02;
  t.plan.ok = true;
  for (int k = 0; k < 3; ++k) {
    t.plan.states.push_back(Vector12::Zero());
    t.plan.reference.push_back(Vector12::Zero());
    t.plan.contacts.push_back({true, true, true, true});
    t.plan.footholds.push_back(zeroFeet());
    if (k < 2) t.plan.forceTrajectory.push_back(zeroFeet());
  }
  writeTrajectory(t, dir, "test");
  std::ifstream in(dir + "/trajectory.csv");
  const std::string good((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string header = good.substr(0, good.find('\n') + 1);
  EXPECT_EQ(error(good), "no error");
  EXPECT_NE(error(header + "0,1,1\n").find("trajectory.csv:2: 3 columns"), std::string::npos);
  std::string nan = good;
  nan.replace(nan.rfind('0'), 1, "nan");
  EXPECT_NE(error(nan).find("trajectory.csv:4: 'nan' is not a number"), std::string::npos) << error(nan);
  EXPECT_NE(error(header).find("at least two rows"), std::string::npos);
  // a plan that failed, by its metadata.json
  t.plan.ok = false;
  writeTrajectory(t, dir, "test");
  EXPECT_NE(error(good).find("says the plan failed"), std::string::npos) << error(good);
  std::filesystem::remove_all(dir);
}

TEST(Offline, OurLinearSolverPlansWhatMumpsPlans) {
  const CentroidalFormulation f(OcpConfig{}, soloConstants(), Variant::Footsteps);
  const VelocityProfile profile({{0.0, 0.0, 0.0, 0.0}, {1.0, 0.4, 0.0, 0.2}, {2.0, 0.4, 0.0, 0.2}});
  IpoptSettings ours = offlineSettings(), mumps = offlineSettings();
  ours.options["linear_solver"] = "ldlt";
  mumps.options["linear_solver"] = "mumps";
  const MpcSolution a = planOffline(f, profile, GaitType::Trot, ours, soloComHeight()).plan;
  const MpcSolution b = planOffline(f, profile, GaitType::Trot, mumps, soloComHeight()).plan;
  ASSERT_TRUE(a.ok) << a.status;
  EXPECT_STREQ(a.status, b.status);
  EXPECT_NEAR(a.iterations, b.iterations, 0.1 * b.iterations);
  const double worst = planDifference(a, b);  // states, forces and footholds
  EXPECT_LT(worst, 1e-8);
  std::printf("offline, 100 nodes: %d iterations with ldlt, %d with MUMPS; plans differ by %.1e\n", a.iterations,
              b.iterations, worst);
}
