#pragma once
// Helpers shared by the algorithm files (not installed, not public).
#include <cmath>

#include "robot/algorithms.hpp"

namespace robot::detail {

/// parentMi(q) = placement · rotation about the joint axis by the angle qi.
inline SE3 jointTransform(const Body& body, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  Matrix3 R;
  switch (body.type) {
    case JointType::RevoluteX: R << 1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c; break;
    case JointType::RevoluteY: R << c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c; break;
    case JointType::RevoluteZ: R << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0; break;
    default: {
      const Matrix3 K = skew(body.axis);
      R = Matrix3::Identity() + s * K + (1.0 - c) * K * K;
    }
  }
  if (body.placementRotated) return {body.placement.R * R, body.placement.p};
  return {R, body.placement.p};
}

/// Fills liMi and oMi of every body from q; the base's liMi = oMi = the base placement.
inline void placements(const Model& model, Data& data, const Eigen::Ref<const ConfigVector>& q) {
  data.oMi[0] = basePlacement(q);
  data.liMi[0] = data.oMi[0];
  for (int i = 1; i < model.nbodies(); ++i) {
    const Body& b = model.bodies[i];
    data.liMi[i] = jointTransform(b, q[b.idxQ]);
    data.oMi[i] = data.oMi[b.parent] * data.liMi[i];
  }
}

}  // namespace robot::detail
