// Simulation speed (standing under the joint PD, 1 kHz control) and the dynamics against Bullet's own.
#include <benchmark/benchmark.h>

#include "robot/robot.hpp"
#include "sim/bullet_simulation.hpp"
#include "sim/centroidal_plant.hpp"

namespace {

using namespace robot;

const Model& solo() {
  static const Model m = solo12::loadModel();
  return m;
}

JointCommand standingCommand() {
  JointCommand cmd;
  cmd.q = solo12::qInit();
  cmd.tau = solo12::standingTorques(solo(), cmd.q);
  cmd.kp.setConstant(3.0);
  cmd.kd.setConstant(0.3);
  return cmd;
}

// One iteration = one 1 ms control period; "realtime" = simulated seconds per wall second.
void BM_SimulateStanding(benchmark::State& st) {
  sim::SimConfig config;
  config.substeps = static_cast<int>(st.range(0));
  sim::BulletSimulation simulation(solo(), config);
  const JointCommand cmd = standingCommand();
  for (auto _ : st) {
    simulation.send(cmd);
    benchmark::DoNotOptimize(simulation.read().q.data());
  }
  st.counters["realtime"] = benchmark::Counter(config.controlPeriod, benchmark::Counter::kIsIterationInvariantRate);
  if (std::abs(simulation.groundTruth().q[2] - solo12::standingConfiguration(solo(), cmd.q)[2]) > 0.01) {
    st.SkipWithError("the robot did not stand");
  }
}
BENCHMARK(BM_SimulateStanding)->Arg(1)->Arg(4)->ArgName("substeps");

struct RandomStates {
  std::vector<ConfigVector> q;
  std::vector<TangentVector> v, tau;
  RandomStates() {
    for (int k = 0; k < 32; ++k) {
      q.push_back(randomConfiguration(solo(), k));
      std::srand(k);
      v.push_back(TangentVector::Random(18));
      TangentVector t = TangentVector::Zero(18);
      t.tail<12>() = JointVector::Random() * 2.5;
      tau.push_back(t);
    }
  }
};
const RandomStates& states() {
  static const RandomStates s;
  return s;
}

void BM_OurForwardDynamics(benchmark::State& st) {
  Data data(solo());
  int k = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(forwardDynamics(solo(), data, states().q[k], states().v[k], states().tau[k]).data());
    k = (k + 1) % 32;
  }
}
BENCHMARK(BM_OurForwardDynamics);

void BM_OurRnea(benchmark::State& st) {
  Data data(solo());
  int k = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(rnea(solo(), data, states().q[k], states().v[k], states().tau[k]).data());
    k = (k + 1) % 32;
  }
}
BENCHMARK(BM_OurRnea);

// Bullet's articulated-body algorithm, including setting the multibody's coordinates.
void BM_BulletForwardDynamics(benchmark::State& st) {
  sim::BulletSimulation simulation(solo(), sim::SimConfig{});
  int k = 0;
  for (auto _ : st) {
    const JointVector tau = states().tau[k].tail<12>();
    benchmark::DoNotOptimize(simulation.forwardDynamics(states().q[k], states().v[k], tau).data());
    k = (k + 1) % 32;
  }
}
BENCHMARK(BM_BulletForwardDynamics);

// One 20 ms MPC interval of the CVODE centroidal plant (forces held).
void BM_CentroidalPlantInterval(benchmark::State& st) {
  Data data(solo());
  const Matrix3 I = centroidalCompositeInertia(solo(), data, configuration(solo(), Vector3::Zero(), Matrix3::Identity(), solo12::qInit()));
  sim::CentroidalPlant plant(solo().mass, I, solo().gravity, st.range(0) == 6 ? 1e-6 : 1e-8);
  sim::CentroidalPlant::Forces f{}, r{};
  for (int i = 0; i < 4; ++i) f[i] = Vector3(0.3, -0.2, solo().mass * 9.81 / 4.0 + 0.5), r[i] = Vector3(i < 2 ? 0.19 : -0.19, i % 2 ? -0.15 : 0.15, -0.22);
  for (auto _ : st) {
    plant.reset({});  // the same interval every time (held forces would otherwise spin the body up)
    plant.step(0.02, f, r);
    benchmark::DoNotOptimize(plant.state().p.data());
  }
}
BENCHMARK(BM_CentroidalPlantInterval)->Arg(6)->Arg(8)->ArgName("rtol_exp");

}  // namespace

BENCHMARK_MAIN();
