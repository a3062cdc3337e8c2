#pragma once
// What solo12_walk's and solo12_run's run folders share (private to the experiments library).
#include <array>
#include <cstdio>
#include <string>
#include <vector>

#include "experiments/walk.hpp"
#include "wbc/controller.hpp"

namespace experiments::detail {

/// A file written with stdio; throws naming the path if it cannot be opened.
class File {
 public:
  explicit File(const std::string& path);
  ~File();
  File(const File&) = delete;
  File& operator=(const File&) = delete;
  std::FILE* get() const { return f_; }
  void flush() const { std::fflush(f_); }

 private:
  std::FILE* f_;
};

/// Planar velocity (forward, lateral, yaw rate) in the heading frame of a base with orientation R and
/// world linear and angular velocity.
robot::Vector3 headingVelocity(const robot::Matrix3& R, const robot::Vector3& vWorld, const robot::Vector3& wWorld);
/// The p-quantile (0–1) by linear interpolation; 0 for no samples.
double percentile(std::vector<double> v, double p);
/// A JSON string literal.
std::string quote(const std::string& text);
/// metadata.json: tool, version, date (UTC), command, MPC and the folder's files.
void writeMetadata(const std::string& outDir, const std::string& command, const std::string& mpc,
                   const std::vector<std::string>& files);
/// mpc.csv: one row per MPC update of the controller's log.
void writeMpcLog(const std::vector<wbc::MpcRecord>& log, const std::string& path);

/// The primary solver over a run's MPC log: wall and declared (time_model) time per update, the
/// injected failures left out (s); the largest friction and kinematic violations of its own plans used
/// (a fallback plan is the DDP's) (N, m²).
struct SolveStats {
  double median = 0.0, p99 = 0.0, max = 0.0, modelMedian = 0.0, modelP99 = 0.0;
  double plannedFriction = 0.0, plannedKinematic = 0.0;
};
SolveStats solveStats(const std::vector<wbc::MpcRecord>& log);

/// summary.json's "tracking": {"vx": {...}, "vy": {...}, "wz": {...}}.
std::string trackingJson(const std::array<ComponentTracking, 3>& tracking);
/// summary.json's "fallbacks": the controller's counters of the fallback chain.
std::string fallbacksJson(const wbc::ControllerStats& stats);

}  // namespace experiments::detail
