#include "robot/solo12.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <limits>

#include "robot/statics.hpp"

namespace robot::solo12 {

namespace {
std::string& chosenDataDirectory() {
  static std::string dir;
  return dir;
}
bool holdsData(const std::filesystem::path& dir) { return std::filesystem::exists(dir / "robot/models/solo12.urdf"); }
}  // namespace

void setDataDirectory(const std::string& dir) { chosenDataDirectory() = dir; }

std::string dataDirectory() {
  if (!chosenDataDirectory().empty()) return chosenDataDirectory();
  if (const char* dir = std::getenv("SOLO12_DATA_DIR"); dir && *dir) return dir;
  // the file this code was loaded from: the executable it is linked into (static libraries), or a
  // shared object such as the Python module, not the program that loaded it
  Dl_info self{};
  if (dladdr(reinterpret_cast<void*>(&dataDirectory), &self) != 0 && self.dli_fname && *self.dli_fname) {
    std::error_code ec;
    const std::filesystem::path file = std::filesystem::canonical(self.dli_fname, ec);
    const std::filesystem::path installed = (file.parent_path() / SOLO_INSTALL_RELATIVE_DATA_DIR).lexically_normal();
    if (!ec && holdsData(installed)) return installed.string();
  }
  if (holdsData(SOLO_SOURCE_DATA_DIR)) return SOLO_SOURCE_DATA_DIR;
  return SOLO_INSTALL_DATA_DIR;
}

std::string defaultUrdfPath() { return dataDirectory() + "/robot/models/solo12.urdf"; }

Model loadModel() { return loadModel(defaultUrdfPath()); }

Model loadModel(const std::string& urdfPath) {
  Model model = loadUrdfModel(urdfPath);
  if (model.njoints() != 12) {
    throw ModelError(urdfPath + ": a Solo-12 has 12 actuated joints, this model has " +
                     std::to_string(model.njoints()));
  }
  footFrameIds(model);  // throw naming the missing frame
  shoulderFrameIds(model);
  return model;
}

std::array<int, kLegs> footFrameIds(const Model& model) {
  std::array<int, kLegs> ids{};
  for (int i = 0; i < kLegs; ++i) ids[i] = model.frameId(kLegNames[i] + "_FOOT");
  return ids;
}

std::array<int, kLegs> shoulderFrameIds(const Model& model) {
  std::array<int, kLegs> ids{};
  for (int i = 0; i < kLegs; ++i) ids[i] = model.frameId(kLegNames[i] + "_SHOULDER");
  return ids;
}

Eigen::VectorXd qInit() {
  Eigen::VectorXd q(12);
  for (int leg = 0; leg < kLegs; ++leg) q.segment<3>(3 * leg) << 0.0, 0.9, -1.64;
  return q;
}

ConfigVector standingConfiguration(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& qj, double x,
                                   double y, double groundHeight) {
  ConfigVector q = configuration(model, Vector3(x, y, 0.0), Matrix3::Identity(), qj);
  Data data(model);
  forwardKinematics(model, data, q);
  double lowest = std::numeric_limits<double>::infinity();
  for (int id : footFrameIds(model)) lowest = std::min(lowest, data.oMf[id].p.z());
  q[2] = groundHeight + kFootRadius - lowest;
  return q;
}

Eigen::VectorXd standingTorques(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& qj) {
  Data data(model);
  const auto feet = footFrameIds(model);
  return staticEquilibrium(model, data, standingConfiguration(model, qj), {feet.begin(), feet.end()}).tau;
}

}  // namespace robot::solo12
