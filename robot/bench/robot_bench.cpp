// Timings of the rigid-body algorithms on the Solo-12 (one core). Random states, cycled.
#include <benchmark/benchmark.h>

#include <stdexcept>

#include "robot/robot.hpp"

namespace {

using namespace robot;

struct States {
  static constexpr int kCount = 64;
  Model model = solo12::loadModel();
  std::vector<ConfigVector> q;
  std::vector<Eigen::VectorXd> v, a;
  States() {
    for (int k = 0; k < kCount; ++k) {
      q.push_back(randomConfiguration(model, k));
      std::srand(k);
      v.push_back(Eigen::VectorXd::Random(model.nv));
      a.push_back(Eigen::VectorXd::Random(model.nv));
    }
  }
};

const States& states() {
  static const States s;
  return s;
}

void BM_Rnea(benchmark::State& st) {
  const States& s = states();
  Data data(s.model);
  int k = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(rnea(s.model, data, s.q[k], s.v[k], s.a[k]).data());
    k = (k + 1) % States::kCount;
  }
}
BENCHMARK(BM_Rnea);

void BM_NonLinearEffects(benchmark::State& st) {
  const States& s = states();
  Data data(s.model);
  int k = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(nonLinearEffects(s.model, data, s.q[k], s.v[k]).data());
    k = (k + 1) % States::kCount;
  }
}
BENCHMARK(BM_NonLinearEffects);

void BM_Crba(benchmark::State& st) {
  const States& s = states();
  Data data(s.model);
  int k = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(crba(s.model, data, s.q[k]).data());
    k = (k + 1) % States::kCount;
  }
}
BENCHMARK(BM_Crba);

// What the WBC needs each tick: kinematics to second order, the 4 foot Jacobians and their drifts J̇v.
void BM_KinematicsFootJacobiansDrift(benchmark::State& st) {
  const States& s = states();
  Data data(s.model);
  const auto feet = solo12::footFrameIds(s.model);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(s.model.nv);
  std::array<Matrix6X, 4> J;
  for (auto& j : J) j.resize(6, s.model.nv);
  std::array<Motion, 4> drift;
  int k = 0;
  for (auto _ : st) {
    forwardKinematics(s.model, data, s.q[k], s.v[k], zero);
    for (int f = 0; f < 4; ++f) {
      frameJacobian(s.model, data, feet[f], ReferenceFrame::LOCAL_WORLD_ALIGNED, J[f]);
      drift[f] = frameClassicalAcceleration(s.model, data, feet[f], ReferenceFrame::LOCAL_WORLD_ALIGNED);
    }
    benchmark::DoNotOptimize(J[3].data());
    benchmark::DoNotOptimize(drift[3].v.data());
    k = (k + 1) % States::kCount;
  }
}
BENCHMARK(BM_KinematicsFootJacobiansDrift);

void BM_ForwardKinematicsPlacements(benchmark::State& st) {
  const States& s = states();
  Data data(s.model);
  int k = 0;
  for (auto _ : st) {
    forwardKinematics(s.model, data, s.q[k]);
    benchmark::DoNotOptimize(data.oMf.back().p.data());
    k = (k + 1) % States::kCount;
  }
}
BENCHMARK(BM_ForwardKinematicsPlacements);

void BM_CentroidalCompositeInertia(benchmark::State& st) {
  const States& s = states();
  Data data(s.model);
  int k = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(centroidalCompositeInertia(s.model, data, s.q[k]).data());
    k = (k + 1) % States::kCount;
  }
}
BENCHMARK(BM_CentroidalCompositeInertia);

void BM_JacobianCenterOfMass(benchmark::State& st) {
  const States& s = states();
  Data data(s.model);
  int k = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(jacobianCenterOfMass(s.model, data, s.q[k]).data());
    k = (k + 1) % States::kCount;
  }
}
BENCHMARK(BM_JacobianCenterOfMass);

}  // namespace

BENCHMARK_MAIN();
