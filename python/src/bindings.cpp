// Python bindings (pybind11): the model and its rigid-body algorithms, one MPC problem solved by DDP or
// Ipopt, and a closed-loop walk. Errors of ours arrive as solo12.ConfigError / solo12.ModelError
// (ValueError subclasses) with the CLI's messages. Arrays are NumPy; the walk's time series are handed
// over without a copy.
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <memory>

#include "experiments/walk.hpp"
#include "ocp/ipopt_mpc.hpp"
#include "ocp/mpc.hpp"
#include "robot/robot.hpp"

namespace py = pybind11;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

/// An immutable robot::Model with its own robot::Data (the model/data split, one Data per Python
/// object: not for use from several threads at once).
struct PyModel {
  explicit PyModel(const std::string& path)
      : model(path.empty() ? robot::solo12::loadModel() : robot::solo12::loadModel(path)),
        data(model),
        urdf(path.empty() ? robot::solo12::defaultUrdfPath() : path) {}
  robot::Model model;
  robot::Data data;
  std::string urdf;

  int frame(const std::string& name) const { return model.frameId(name); }
};

robot::ReferenceFrame referenceFrame(const std::string& name) {
  if (name == "world") return robot::ReferenceFrame::WORLD;
  if (name == "local") return robot::ReferenceFrame::LOCAL;
  if (name == "local_world_aligned") return robot::ReferenceFrame::LOCAL_WORLD_ALIGNED;
  throw std::invalid_argument("reference frame '" + name + "': must be world, local or local_world_aligned");
}

/// A 1-D NumPy array owning `values` (moved, not copied).
py::array_t<double> ownedArray(std::vector<double>&& values) {
  auto* owner = new std::vector<double>(std::move(values));
  py::capsule free(owner, [](void* p) { delete static_cast<std::vector<double>*>(p); });
  return py::array_t<double>({owner->size()}, {sizeof(double)}, owner->data(), free);
}

/// timeseries.csv as {column: array}, each column's values moved into NumPy (empty cells are NaN).
py::dict timeseriesArrays(const std::string& path) {
  py::dict out;
  for (auto& [name, values] : experiments::readTimeseries(path)) out[py::str(name)] = ownedArray(std::move(values));
  return out;
}

/// One MPC of the paper's Table I over the Solo-12 model, solved update after update (warm starts).
class PyMpc {
 public:
  PyMpc(const std::string& variant, const std::string& solver, const std::string& ocpYaml, const std::string& settingsYaml)
      : model_(robot::solo12::loadModel()),
        constants_(ocp::RobotConstants::fromModel(model_, robot::solo12::qInit())),
        formulation_(robot::config::parse<ocp::OcpConfig>(ocpYaml, "ocp"), constants_, ocp::parseVariant(variant)),
        gait_(ocp::GaitType::Trot) {
    if (solver == "ddp") {
      mpc_ = std::make_unique<ocp::DdpMpc>(formulation_, robot::config::parse<ocp::DdpSettings>(settingsYaml, "settings"));
    } else if (solver == "ipopt") {
      mpc_ = std::make_unique<ocp::IpoptMpc>(formulation_, robot::config::parse<ocp::IpoptSettings>(settingsYaml, "settings"));
    } else if (solver == "al-ddp") {  // (its FDDP's line search and regularisation: DdpSettings' defaults)
      mpc_ = std::make_unique<ocp::DdpMpc>(formulation_, ocp::DdpSettings{},
                                           robot::config::parse<ocp::AlDdpSettings>(settingsYaml, "settings"));
    } else {
      throw robot::config::ConfigError("key 'solver' = " + solver + ": must be 'ddp', 'ipopt' or 'al-ddp'");
    }
  }

  py::dict update(const Eigen::Matrix<double, 12, 1>& x0, const Eigen::Matrix<double, 4, 3>& feet,
                  const Eigen::Vector3d& reference, const std::optional<Eigen::Vector3d>& velocity,
                  std::optional<double> height) {
    ocp::MpcInput in;
    in.x0 = x0;
    for (int i = 0; i < 4; ++i) in.feet[i] = feet.row(i).transpose();
    in.reference = {reference[0], reference[1], reference[2]};
    in.velocity = velocity ? *velocity : Eigen::Vector3d(x0[6], x0[7], 0.0);
    in.height = height ? *height : constants_.comHeight;
    if (!x0.allFinite() || !feet.allFinite() || !reference.allFinite() || !in.velocity.allFinite() || !std::isfinite(in.height)) {
      throw robot::config::ConfigError("Mpc.update: a non-finite input (x0, feet, reference, velocity or height)");
    }
    const ocp::MpcSolution& s = mpc_->update(in, gait_);
    const int N = static_cast<int>(s.states.size()) - 1;
    py::dict out;
    out["ok"] = s.ok;
    out["status"] = std::string(s.status);
    out["iterations"] = s.iterations;
    out["cost"] = s.cost;
    out["solve_seconds"] = s.solveSeconds;
    out["model_seconds"] = s.modelSeconds;
    Eigen::Matrix<double, 4, 3> forces;
    for (int i = 0; i < 4; ++i) forces.row(i) = s.forces[i].transpose();
    out["forces"] = forces;
    MatrixXd states(N + 1, 12), ref(N + 1, 12);
    py::array_t<double> footholds({N + 1, 4, 3}), trajectory({N, 4, 3});
    py::array_t<bool> contacts({N + 1, 4});
    auto fh = footholds.mutable_unchecked<3>();
    auto ft = trajectory.mutable_unchecked<3>();
    auto ct = contacts.mutable_unchecked<2>();
    for (int k = 0; k <= N; ++k) {
      states.row(k) = s.states[k].transpose();
      ref.row(k) = s.reference[k].transpose();
      for (int i = 0; i < 4; ++i) {
        ct(k, i) = s.contacts[k][i];
        for (int a = 0; a < 3; ++a) {
          fh(k, i, a) = s.footholds[k][i][a];
          if (k < N) ft(k, i, a) = s.forceTrajectory[k][i][a];
        }
      }
    }
    out["states"] = states;
    out["reference"] = ref;
    out["footholds"] = footholds;
    out["force_trajectory"] = trajectory;
    out["contacts"] = contacts;
    out["friction_violation"] = ocp::frictionViolation(formulation_, s);
    out["kinematic_violation"] = ocp::kinematicViolation(formulation_, s);
    return out;
  }

  void shiftGait() { gait_.roll(); }
  void reset() { mpc_->reset(); }
  std::string name() const { return mpc_->name(); }
  const ocp::RobotConstants& constants() const { return constants_; }

 private:
  robot::Model model_;
  ocp::RobotConstants constants_;
  ocp::CentroidalFormulation formulation_;
  ocp::GaitSchedule gait_;
  std::unique_ptr<ocp::CentroidalMpc> mpc_;
};

/// A closed-loop walk from a config (YAML or JSON text), written to outDir; progress(line) about once
/// per simulated second. Returns the run folder's time series; the summary is its summary.json.
py::dict walk(const std::string& configText, const std::string& outDir, const std::function<void(const std::string&)>& progress) {
  const experiments::WalkConfig config = robot::config::parse<experiments::WalkConfig>(configText, "config");
  std::atomic<bool> stop{false};
  {
    py::gil_scoped_release release;
    std::function<void(const std::string&)> report = [&](const std::string& line) {
      py::gil_scoped_acquire acquire;
      if (PyErr_CheckSignals() != 0) {  // Ctrl-C in Python: end the run as interrupted, keep its files
        PyErr_Clear();
        stop = true;
        return;
      }
      if (progress) progress(line);
    };
    experiments::runWalk(config, outDir, "python: solo12.walk", report, &stop);
  }
  return timeseriesArrays(outDir + "/timeseries.csv");
}

}  // namespace

PYBIND11_MODULE(_solo12, m) {
  m.doc() = "Solo-12 control: the model and its algorithms, the centroidal MPCs (DDP, Ipopt), closed-loop walks in Bullet";
  py::register_exception<robot::config::ConfigError>(m, "ConfigError", PyExc_ValueError);
  py::register_exception<robot::ModelError>(m, "ModelError", PyExc_ValueError);

  m.def("data_directory", &robot::solo12::dataDirectory, "The folder of the URDF and the configs");
  m.def("q_init", [] { return VectorXd(robot::solo12::qInit()); }, "The walking posture's 12 joint angles (rad)");

  py::class_<PyModel>(m, "Model", "The Solo-12 model (URDF → floating base + 12 revolute joints) and its algorithms")
      .def(py::init<const std::string&>(), py::arg("urdf") = "")
      .def_readonly("urdf", &PyModel::urdf)
      .def_property_readonly("nq", [](const PyModel& p) { return p.model.nq; })
      .def_property_readonly("nv", [](const PyModel& p) { return p.model.nv; })
      .def_property_readonly("mass", [](const PyModel& p) { return p.model.mass; })
      .def_property_readonly("frames", [](const PyModel& p) {
        std::vector<std::string> names;
        for (const auto& f : p.model.frames) names.push_back(f.name);
        return names;
      })
      .def("standing_configuration",
           [](const PyModel& p, const std::optional<VectorXd>& qj) {
             return VectorXd(robot::solo12::standingConfiguration(p.model, qj ? *qj : robot::solo12::qInit()));
           },
           py::arg("joints") = py::none(), "q (19) standing on four feet at the joints (default q_init)")
      .def("rnea", [](PyModel& p, const VectorXd& q, const VectorXd& v, const VectorXd& a) {
             return VectorXd(robot::rnea(p.model, p.data, q, v, a));
           }, py::arg("q"), py::arg("v"), py::arg("a"), "τ = M(q) a + b(q, v)")
      .def("crba", [](PyModel& p, const VectorXd& q) { return MatrixXd(robot::crba(p.model, p.data, q)); },
           py::arg("q"), "the joint-space mass matrix M(q)")
      .def("nonlinear_effects", [](PyModel& p, const VectorXd& q, const VectorXd& v) {
             return VectorXd(robot::nonLinearEffects(p.model, p.data, q, v));
           }, py::arg("q"), py::arg("v"))
      .def("gravity", [](PyModel& p, const VectorXd& q) { return VectorXd(robot::gravityTerm(p.model, p.data, q)); },
           py::arg("q"))
      .def("forward_dynamics", [](PyModel& p, const VectorXd& q, const VectorXd& v, const VectorXd& tau) {
             return VectorXd(robot::forwardDynamics(p.model, p.data, q, v, tau));
           }, py::arg("q"), py::arg("v"), py::arg("tau"))
      .def("center_of_mass", [](PyModel& p, const VectorXd& q) {
             return Eigen::Vector3d(robot::centerOfMass(p.model, p.data, q));
           }, py::arg("q"))
      .def("frame_placement", [](PyModel& p, const VectorXd& q, const std::string& frame) {
             robot::forwardKinematics(p.model, p.data, q);
             const robot::SE3& x = p.data.oMf[p.frame(frame)];
             return py::make_tuple(Eigen::Matrix3d(x.R), Eigen::Vector3d(x.p));
           }, py::arg("q"), py::arg("frame"), "(R, p) of a frame in the world")
      .def("frame_jacobian", [](PyModel& p, const VectorXd& q, const std::string& frame, const std::string& rf) {
             robot::forwardKinematics(p.model, p.data, q);
             robot::Matrix6X J = robot::Matrix6X::Zero(6, p.model.nv);
             robot::frameJacobian(p.model, p.data, p.frame(frame), referenceFrame(rf), J);
             return MatrixXd(J);
           }, py::arg("q"), py::arg("frame"), py::arg("reference") = "local_world_aligned",
           "6 × nv: [linear; angular]");

  py::class_<PyMpc>(m, "Mpc", "One of the paper's MPCs (linear, nonlinear, footsteps) by DDP (penalties), Ipopt (hard constraints) or "
                          "the constrained DDP (al-ddp: the same constraints by an augmented Lagrangian)")
      .def(py::init<const std::string&, const std::string&, const std::string&, const std::string&>(),
           py::arg("variant") = "footsteps", py::arg("solver") = "ddp", py::arg("ocp") = "{}", py::arg("settings") = "{}")
      .def("update", &PyMpc::update, py::arg("x0"), py::arg("feet"), py::arg("reference"),
           py::arg("velocity") = py::none(), py::arg("height") = py::none(),
           "Solve one update from x0 = [p, rpy, v, ω] (12), the feet (4 × 3), v* = (vx, vy, wz)")
      .def("shift_gait", &PyMpc::shiftGait, "Advance the trot by one node (the next update's contacts)")
      .def("reset", &PyMpc::reset, "Forget the warm start")
      .def_property_readonly("name", &PyMpc::name)
      .def_property_readonly("com_height", [](const PyMpc& p) { return p.constants().comHeight; })
      .def_property_readonly("shoulders", [](const PyMpc& p) {
        Eigen::Matrix<double, 4, 3> s;
        for (int i = 0; i < 4; ++i) s.row(i) = p.constants().shoulders[i].transpose();
        return s;
      });

  m.def("_walk", &walk, py::arg("config"), py::arg("out_dir"), py::arg("progress") = nullptr);
}
