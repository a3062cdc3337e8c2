// The full loop at 1 kHz: Bullet (one physics step per tick) + estimator + gait + MPC every 20 ticks +
// swing + WBC, with the footstep MPC of each solver, on one core. Counter `real_time` = simulated seconds
// per wall second. Measured over 2 s of the forward scenario (walking time 1–3 s, up to 0.5 m/s), after
// the start-up hold and the first second of walking (untimed).
#include <benchmark/benchmark.h>

#include <chrono>

#include "robot/robot.hpp"
#include "sim/bullet_simulation.hpp"
#include "wbc/controller.hpp"

namespace {

void BM_ClosedLoop(benchmark::State& st, const char* solver, const char* ipoptStart) {
  static const robot::Model model = robot::solo12::loadModel();
  wbc::ControllerConfig config;
  config.variant = ocp::Variant::Footsteps;
  config.solver = robot::config::fromName<wbc::Solver>(solver, "solver");
  config.ipoptStart = robot::config::fromName<wbc::IpoptStart>(ipoptStart, "ipopt_start");
  double simulated = 0.0, wall = 0.0;
  for (auto _ : st) {
    st.PauseTiming();
    sim::BulletSimulation sim(model, sim::SimConfig{});
    wbc::Controller controller(model, config, ocp::VelocityProfile::named("forward"));
    for (int k = 0; k < 1500; ++k) controller.step(sim);
    st.ResumeTiming();
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < 2000; ++k) controller.step(sim);
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    simulated += 2.0;
    if (controller.mode() != wbc::Mode::Walk) st.SkipWithError("the robot left the walking mode");
  }
  st.counters["real_time"] = simulated / wall;
  st.counters["tick_us"] = 1e6 * wall / (simulated * 1000.0);
}
BENCHMARK_CAPTURE(BM_ClosedLoop, footsteps_ddp, "ddp", "ddp")->Unit(benchmark::kMillisecond)->Iterations(5);
// ipopt_start: ddp (the default: Ipopt starts from the DDP plan it is backed by when that plan meets every
// hard constraint) against own (its own warm start on every update)
BENCHMARK_CAPTURE(BM_ClosedLoop, footsteps_ipopt, "ipopt", "ddp")->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_ClosedLoop, footsteps_ipopt_own_start, "ipopt", "own")->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
