#pragma once
// Bounded-size Eigen types for the centroidal OCP: sizes vary per node (3 force components per stance
// foot, 12 or 20 states) but never exceed these bounds, so every buffer lives inline: no heap
// allocation in the solvers, whatever the contact sequence.
#include <Eigen/Core>
#include <array>

#include "robot/spatial.hpp"

namespace ocp {

using robot::Matrix3;
using robot::Vector3;

inline constexpr int kFeet = 4;
inline constexpr int kMaxState = 20;    ///< 12 centroidal + 8 foothold coordinates (footstep variant)
inline constexpr int kMaxControl = 12;  ///< 3 force components × 4 feet

template <int MaxRows, int MaxCols>
using BoundedMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, MaxRows, MaxCols>;
template <int MaxRows>
using BoundedVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, MaxRows, 1>;

using StateVector = BoundedVector<kMaxState>;
using ControlVector = BoundedVector<kMaxControl>;
using MatrixXX = BoundedMatrix<kMaxState, kMaxState>;
using MatrixXU = BoundedMatrix<kMaxState, kMaxControl>;
using MatrixUX = BoundedMatrix<kMaxControl, kMaxState>;
using MatrixUU = BoundedMatrix<kMaxControl, kMaxControl>;

using Contacts = std::array<bool, kFeet>;
using Vector12 = Eigen::Matrix<double, 12, 1>;

using FootVectors = std::array<Vector3, kFeet>;
/// Four vectors of one value each (Eigen's default constructor leaves them uninitialised).
inline FootVectors constantFeet(double value) {
  const Vector3 c = Vector3::Constant(value);
  return {c, c, c, c};
}
inline FootVectors zeroFeet() { return constantFeet(0.0); }

/// Number of feet in stance.
inline int stanceCount(const Contacts& c) { return int(c[0]) + int(c[1]) + int(c[2]) + int(c[3]); }

}  // namespace ocp
