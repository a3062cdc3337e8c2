// Tick jitter of the real-time loop on this machine. Counters in µs: p50, p99 and max of the period
// between wake-ups (a perfect loop: 1000), of the wake-up latency after the due time, and the overruns.
//  - AbsoluteSleep: the loop alone (clock_nanosleep to absolute 1 ms deadlines): the floor.
//  - Loopback/{ddp,ipopt}: solo12_run's loop (runOnRobot) against solo12_board_emulator in its own
//    process over loopback UDP, 3 s of the forward scenario after the 0.5 s hold.
// Real-time priority and locked memory when the process is permitted them (counter `fifo` = 1).
#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <thread>
#include <vector>

#include "experiments/hardware.hpp"
#include "robot/solo12.hpp"
#include "robot/udp.hpp"

namespace {

double quantile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1))];
}

void BM_AbsoluteSleep(benchmark::State& st) {
  const robot::realtime::Status rt = robot::realtime::setUp(true, 80);
  std::vector<double> period, latency;
  for (auto _ : st) {
    double due = robot::realtime::now() + 1e-3, previous = 0.0;
    for (int k = 0; k < 3000; ++k, due += 1e-3) {
      robot::realtime::sleepUntil(due);
      const double wake = robot::realtime::now();
      latency.push_back(wake - due);
      if (k > 0) period.push_back(wake - previous);
      previous = wake;
    }
  }
  st.counters["period_p50_us"] = 1e6 * quantile(period, 0.5);
  st.counters["period_p99_us"] = 1e6 * quantile(period, 0.99);
  st.counters["period_max_us"] = 1e6 * quantile(period, 1.0);
  st.counters["latency_p99_us"] = 1e6 * quantile(latency, 0.99);
  st.counters["fifo"] = rt.priority > 0;
}
BENCHMARK(BM_AbsoluteSleep)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();

/// solo12_board_emulator in its own process (as a user runs it) on a free port; stopped (SIGTERM) on destruction.
class EmulatorProcess {
 public:
  EmulatorProcess() {
    port_ = robot::UdpSocket(robot::Endpoint{"127.0.0.1", 0}).port();  // a free port, released for the emulator
    const std::string out = (std::filesystem::temp_directory_path() / "solo12-realtime-bench-board").string();
    const std::string bin = std::string(SOLO_BIN_DIR) + "/solo12_board_emulator", port = std::to_string(port_);
    const std::string log = out + ".log";
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const char* argv[] = {bin.c_str(), "--port", port.c_str(), "--out", out.c_str(), nullptr};
    const int spawned = posix_spawn(&pid_, bin.c_str(), &actions, nullptr, const_cast<char**>(argv), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (spawned != 0) throw std::runtime_error("cannot start " + bin);
    for (int i = 0; i < 300; ++i) {  // up to 30 s for "listening on"
      std::ifstream f(log);
      const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
      if (text.find("listening on") != std::string::npos) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    throw std::runtime_error(bin + " did not start (see " + log + ")");
  }
  ~EmulatorProcess() {
    ::kill(pid_, SIGTERM);
    int status = 0;
    ::waitpid(pid_, &status, 0);
  }
  int port() const { return port_; }

 private:
  pid_t pid_ = 0;
  int port_ = 0;
};

void BM_Loopback(benchmark::State& st, const char* solver) {
  for (auto _ : st) {
    EmulatorProcess board;
    experiments::RunConfig config;
    config.controller.solver = robot::config::fromName<wbc::Solver>(solver, "solver");
    config.duration = 3.0;
    config.link.boardPort = board.port();
    const std::string out = (std::filesystem::temp_directory_path() / "solo12-realtime-bench").string();
    try {
      const experiments::RunSummary s = experiments::runOnRobot(config, out);
      st.counters["period_p50_us"] = 1e6 * s.period.p50;
      st.counters["period_p99_us"] = 1e6 * s.period.p99;
      st.counters["period_max_us"] = 1e6 * s.period.max;
      st.counters["latency_p99_us"] = 1e6 * s.wakeLatency.p99;
      st.counters["compute_p99_us"] = 1e6 * s.compute.p99;
      st.counters["overruns"] = static_cast<double>(s.overruns);
      st.counters["fifo"] = s.realtime.priority > 0;
      if (!s.completed) st.SkipWithError("the walk did not complete");
    } catch (const std::exception& e) {
      st.SkipWithError(e.what());
    }
  }
}
BENCHMARK_CAPTURE(BM_Loopback, ddp, "ddp")->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();
BENCHMARK_CAPTURE(BM_Loopback, ipopt, "ipopt")->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();

}  // namespace
BENCHMARK_MAIN();
