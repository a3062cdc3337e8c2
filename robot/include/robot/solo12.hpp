#pragma once
// Facts of the Solo-12 quadruped used throughout the project (the URDF holds the rest).
#include <array>
#include <string>

#include "robot/algorithms.hpp"

namespace robot::solo12 {

inline constexpr int kLegs = 4;
/// Leg order everywhere in the project.
inline const std::array<std::string, kLegs> kLegNames = {"FL", "FR", "HL", "HR"};
/// Radius of the foot sphere (m); the FOOT frame is at its centre.
inline constexpr double kFootRadius = 0.0155;
/// IMU position in the base frame (m).
inline const Vector3 kImuPosition(0.1163, 0.0, 0.02);

/// The project's Solo-12 URDF, dataDirectory()/robot/models/solo12.urdf.
std::string defaultUrdfPath();
/// The folder of the project's data, laid out as the source tree (robot/models, ocp/configs,
/// sim/configs, wbc/configs, experiments/configs), the first of: setDataDirectory()'s folder;
/// $SOLO12_DATA_DIR; share/solo12 beside the bin/ of the file this library is linked into (an installed
/// tool finds its own installed data, whatever the prefix, with or without the source tree); the
/// source tree this library was built from, while it is there; the install prefix configured at build time.
std::string dataDirectory();
/// Makes dataDirectory() return `dir` from now on (a program linking the installed package passes the
/// package's solo12_DATA_DIR; see tests/package/main.cpp). Call it before any other thread starts.
void setDataDirectory(const std::string& dir);
/// loadUrdfModel(defaultUrdfPath()), checked to be a Solo-12 (12 joints, the foot and shoulder frames).
Model loadModel();
Model loadModel(const std::string& urdfPath);

/// Frame ids of the feet FL_FOOT, FR_FOOT, HL_FOOT, HR_FOOT.
std::array<int, kLegs> footFrameIds(const Model& model);
/// Frame ids of the shoulders (the HAA joint frames) FL_SHOULDER, ...
std::array<int, kLegs> shoulderFrameIds(const Model& model);

/// Walking posture q_init: [HAA, HFE, KFE] = [0, 0.9, -1.64] on every leg.
Eigen::VectorXd qInit();
/// The configuration with joints qj, the base level with yaw 0 above (x, y), and its height such that
/// the lowest foot sphere touches the ground plane z = groundHeight.
ConfigVector standingConfiguration(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& qj,
                                   double x = 0.0, double y = 0.0, double groundHeight = 0.0);
/// The static feed-forward joint torques of standing at joints qj on all four feet (standingConfiguration):
/// gravity carried through the feet (staticEquilibrium). With them a soft joint PD holds the posture.
Eigen::VectorXd standingTorques(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& qj);

}  // namespace robot::solo12
