#pragma once
// Offline trajectory generation: a whole scenario planned once, by the MPC's own transcription.
#include <string>
#include <vector>

#include "ocp/ipopt_mpc.hpp"

namespace ocp {

/// A planned trajectory over nodes k = 0..N (t_k = k Δt): CoM states, the reference, the forces of
/// nodes 0..N−1 (zero on swing feet), the footholds and contacts of every node.
struct OfflineTrajectory {
  bool ok = false;
  std::string status;
  int iterations = 0;
  double seconds = 0.0;
  double cost = 0.0;
  double dt = 0.02;
  std::vector<Vector12> states, reference;
  std::vector<FootVectors> forces, footholds;
  std::vector<Contacts> contacts;
};

/// Plans `profile` (from rest at the origin, the CoM at `height`, feet under the shoulders) over
/// N = duration / Δt nodes with the formulation's variant (footsteps: every foothold free), cold-started
/// from the reference and the heuristic footholds, solved by Ipopt with `settings` (no warm start).
OfflineTrajectory planOffline(const CentroidalFormulation& f, const VelocityProfile& profile, GaitType gait,
                              const IpoptSettings& settings, double height);

/// Writes trajectory.csv (one row per node: t, contacts, state, reference, forces, footholds) and
/// metadata.json (status, sizes, timing, the command that made it) into `directory` (created).
void writeTrajectory(const OfflineTrajectory& t, const std::string& directory, const std::string& command);

}  // namespace ocp
