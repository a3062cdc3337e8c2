#pragma once
#include <vector>

#include "robot/algorithms.hpp"

namespace robot {

/// Static equilibrium on point contacts: the joint torques τ and contact forces f (world frame, N, 3 per
/// contact) with g(q) = [0₆; τ] + Σ J_cᵢᵀ fᵢ, J_cᵢ the linear rows of contact i's LOCAL_WORLD_ALIGNED
/// Jacobian. f is the least-norm solution of the 6 base rows (the weight shared between the contacts),
/// τ follows from the joint rows. The feed-forward torques that make a joint PD hold a posture.
struct StaticEquilibrium {
  Eigen::VectorXd tau;     ///< nv − 6 joint torques (N·m)
  Eigen::VectorXd forces;  ///< 3 × contacts, world frame (N)
};
StaticEquilibrium staticEquilibrium(const Model& model, Data& data, const Eigen::Ref<const ConfigVector>& q,
                                    const std::vector<int>& contactFrames);

}  // namespace robot
