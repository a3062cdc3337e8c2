#pragma once
// Offline trajectory generation: a whole scenario planned once, by the MPC's own transcription.
#include <string>
#include <vector>

#include "ocp/ipopt_mpc.hpp"

namespace ocp {

/// A planned trajectory over nodes k = 0..N (t_k = k Δt): the plan (states, reference, forces of nodes
/// 0..N−1, footholds and contacts of every node, status, iterations, cost, solve time) and its Δt.
struct OfflineTrajectory {
  MpcSolution plan;
  double dt = 0.02;
};

/// `base` for a whole-scenario solve: no deadline, up to 500 iterations.
IpoptSettings offlineSettings(IpoptSettings base = {});

/// Plans `profile` (from rest at the origin, the CoM at `height`, feet under the shoulders) over
/// N = duration / Δt nodes with the formulation's variant (footsteps: every foothold free), cold-started
/// from the reference and the heuristic footholds, solved by Ipopt with `settings` (no warm start; the
/// deadlines are the MPC's and do not apply: the iteration limit is `options.max_iter`).
OfflineTrajectory planOffline(const CentroidalFormulation& f, const VelocityProfile& profile, GaitType gait,
                              const IpoptSettings& settings, double height);

/// Writes trajectory.csv (one row per node: t, contacts, state, reference, forces, footholds; every value
/// to 17 digits, so that reading it back is lossless) and metadata.json (status, ok, sizes, timing, the
/// command that made it) into `directory` (created).
void writeTrajectory(const OfflineTrajectory& t, const std::string& directory, const std::string& command);

/// Reads a trajectory.csv written by writeTrajectory (the columns exactly as it writes them, at least two
/// rows, Δt from the t column, constant to 1e-9 Δt): the plan's states, references, forces, footholds and
/// contacts, `ok` and status "read from file". An error names the file, the line and the problem; a
/// plan whose metadata.json beside it says "ok": false is refused.
OfflineTrajectory readTrajectory(const std::string& csvPath);

}  // namespace ocp
