// URDF → robot::Model, through urdfdom. urdfdom reports its errors through console_bridge only, so
// the parse captures those messages and turns them into one ModelError naming the file.
#include "robot/model.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <limits>
#include <mutex>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

namespace robot {
namespace {

/// Collects console_bridge messages while installed (console_bridge's handler is process-wide).
class CapturingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
      if (!messages.empty()) messages += "; ";
      messages += text;
    }
  }
  std::string messages;
};

std::mutex& consoleBridgeMutex() {
  static std::mutex m;
  return m;
}

SE3 toSE3(const urdf::Pose& pose) {
  const Eigen::Quaterniond quat(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  return {quat.normalized().toRotationMatrix(), Vector3(pose.position.x, pose.position.y, pose.position.z)};
}

class Builder {
 public:
  Builder(const urdf::ModelInterface& urdf, std::string source) : urdf_(urdf), source_(std::move(source)) {}

  Model build() {
    const urdf::LinkConstSharedPtr root = urdf_.getRoot();
    if (!root) fail("the model has no root link");
    model_.name = urdf_.getName();
    model_.source = source_;

    Body base;
    base.name = root->name;
    base.jointName = "root_joint";
    base.parent = -1;
    base.type = JointType::Free;
    base.idxQ = 0;
    base.idxV = 0;
    base.inertia = linkInertia(*root);
    model_.bodies.push_back(base);
    model_.frames.push_back({root->name, 0, SE3::Identity(), FrameType::Body});
    addCollisions(*root, 0, SE3::Identity());
    addChildren(*root, 0, SE3::Identity());

    finish();
    return std::move(model_);
  }

 private:
  [[noreturn]] void fail(const std::string& what) const { throw ModelError(source_ + ": " + what); }

  Inertia linkInertia(const urdf::Link& link) const {
    if (!link.inertial) fail("link '" + link.name + "' has no <inertial> (mass and inertia are required)");
    const urdf::Inertial& in = *link.inertial;
    if (!std::isfinite(in.mass) || in.mass <= 0.0) {
      fail("link '" + link.name + "' has mass " + std::to_string(in.mass) + " (must be positive and finite)");
    }
    Matrix3 I;
    I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    if (!I.allFinite()) fail("link '" + link.name + "' has a non-finite inertia");
    const Eigen::SelfAdjointEigenSolver<Matrix3> eig(I);
    if (eig.eigenvalues().minCoeff() <= 0.0) {
      fail("link '" + link.name + "' has an inertia tensor that is not positive definite");
    }
    const SE3 origin = toSE3(in.origin);
    return Inertia::FromCom(in.mass, origin.p, origin.R * I * origin.R.transpose());
  }

  // Adds the subtree below `link`, whose frame sits at `bodyMlink` in body `body`.
  void addChildren(const urdf::Link& link, int body, const SE3& bodyMlink) {
    std::vector<urdf::JointSharedPtr> joints = link.child_joints;
    std::sort(joints.begin(), joints.end(), [](const auto& a, const auto& b) { return a->name < b->name; });
    for (const urdf::JointSharedPtr& joint : joints) {
      const urdf::LinkConstSharedPtr child = urdf_.getLink(joint->child_link_name);
      if (!child) fail("joint '" + joint->name + "' names a missing child link '" + joint->child_link_name + "'");
      const SE3 bodyMjoint = bodyMlink * toSE3(joint->parent_to_joint_origin_transform);
      switch (joint->type) {
        case urdf::Joint::FIXED: {
          model_.bodies[body].inertia += linkInertia(*child).transformedBy(bodyMjoint);
          model_.frames.push_back({child->name, body, bodyMjoint, FrameType::Fixed});
          addCollisions(*child, body, bodyMjoint);
          addChildren(*child, body, bodyMjoint);
          break;
        }
        case urdf::Joint::REVOLUTE:
        case urdf::Joint::CONTINUOUS:
          addRevolute(*joint, *child, body, bodyMjoint);
          break;
        default:
          fail("joint '" + joint->name + "' has type " + typeName(joint->type) +
               "; only revolute, continuous and fixed joints are supported below the floating base");
      }
    }
  }

  void addRevolute(const urdf::Joint& joint, const urdf::Link& child, int parent, const SE3& parentMjoint) {
    Vector3 axis(joint.axis.x, joint.axis.y, joint.axis.z);
    if (!axis.allFinite() || axis.norm() < 1e-12) fail("joint '" + joint.name + "' has a zero or invalid axis");
    axis.normalize();

    Body b;
    b.name = child.name;
    b.jointName = joint.name;
    b.parent = parent;
    b.axis = axis;
    b.type = JointType::Revolute;
    for (int k = 0; k < 3; ++k) {
      if (std::abs(axis[k] - 1.0) < 1e-12) b.type = static_cast<JointType>(static_cast<int>(JointType::RevoluteX) + k);
    }
    b.placement = parentMjoint;
    b.placementRotated = !parentMjoint.R.isIdentity(1e-14);
    b.inertia = linkInertia(child);
    const int index = static_cast<int>(model_.jointNames.size());
    b.idxQ = 7 + index;
    b.idxV = 6 + index;

    double lower = -std::numeric_limits<double>::infinity(), upper = -lower;
    double velocity = std::numeric_limits<double>::infinity(), effort = velocity;
    if (joint.limits) {
      if (joint.type == urdf::Joint::REVOLUTE) {
        lower = joint.limits->lower;
        upper = joint.limits->upper;
        if (!(lower < upper)) {
          fail("joint '" + joint.name + "' has position limits [" + std::to_string(lower) + ", " +
               std::to_string(upper) + "] (lower must be below upper)");
        }
      }
      if (joint.limits->velocity > 0.0) velocity = joint.limits->velocity;
      if (joint.limits->effort > 0.0) effort = joint.limits->effort;
    }
    limits_.push_back({lower, upper, velocity, effort});

    model_.jointNames.push_back(joint.name);
    model_.bodies.push_back(b);
    const int body = model_.nbodies() - 1;
    model_.frames.push_back({child.name, body, SE3::Identity(), FrameType::Body});
    addCollisions(child, body, SE3::Identity());
    addChildren(child, body, SE3::Identity());
  }

  void addCollisions(const urdf::Link& link, int body, const SE3& bodyMlink) {
    for (const urdf::CollisionSharedPtr& c : link.collision_array) {
      if (!c || !c->geometry) continue;
      CollisionShape shape;
      shape.link = link.name;
      shape.body = body;
      shape.placement = bodyMlink * toSE3(c->origin);
      switch (c->geometry->type) {
        case urdf::Geometry::SPHERE: {
          const auto& g = static_cast<const urdf::Sphere&>(*c->geometry);
          shape.type = CollisionShape::Type::Sphere;
          shape.size = Vector3(g.radius, g.radius, g.radius);
          break;
        }
        case urdf::Geometry::BOX: {
          const auto& g = static_cast<const urdf::Box&>(*c->geometry);
          shape.type = CollisionShape::Type::Box;
          shape.size = Vector3(g.dim.x, g.dim.y, g.dim.z);
          break;
        }
        case urdf::Geometry::CYLINDER: {
          const auto& g = static_cast<const urdf::Cylinder&>(*c->geometry);
          shape.type = CollisionShape::Type::Cylinder;
          shape.size = Vector3(g.radius, g.radius, g.length);
          break;
        }
        default:
          fail("link '" + link.name + "' has a collision mesh; only sphere, box and cylinder are supported");
      }
      if (!shape.size.allFinite() || shape.size.minCoeff() <= 0.0) {
        fail("link '" + link.name + "' has a collision shape with a non-positive size");
      }
      model_.collisions.push_back(shape);
    }
  }

  void finish() {
    const int nj = static_cast<int>(model_.jointNames.size());
    model_.nq = 7 + nj;
    model_.nv = 6 + nj;
    model_.lowerPositionLimit.resize(nj);
    model_.upperPositionLimit.resize(nj);
    model_.velocityLimit.resize(nj);
    model_.effortLimit.resize(nj);
    for (int j = 0; j < nj; ++j) {
      model_.lowerPositionLimit[j] = limits_[j][0];
      model_.upperPositionLimit[j] = limits_[j][1];
      model_.velocityLimit[j] = limits_[j][2];
      model_.effortLimit[j] = limits_[j][3];
    }
    model_.mass = 0.0;
    for (const Body& b : model_.bodies) model_.mass += b.inertia.m;
  }

  static std::string typeName(int type) {
    switch (type) {
      case urdf::Joint::PRISMATIC: return "prismatic";
      case urdf::Joint::FLOATING: return "floating";
      case urdf::Joint::PLANAR: return "planar";
      default: return "unknown";
    }
  }

  const urdf::ModelInterface& urdf_;
  std::string source_;
  Model model_;
  std::vector<std::array<double, 4>> limits_;
};

}  // namespace

int Model::frameId(const std::string& frameName) const {
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (frames[i].name == frameName) return static_cast<int>(i);
  }
  throw ModelError(source + ": no frame named '" + frameName + "'");
}

bool Model::hasFrame(const std::string& frameName) const {
  return std::any_of(frames.begin(), frames.end(), [&](const Frame& f) { return f.name == frameName; });
}

int Model::jointId(const std::string& joint) const {
  const auto it = std::find(jointNames.begin(), jointNames.end(), joint);
  if (it == jointNames.end()) throw ModelError(source + ": no actuated joint named '" + joint + "'");
  return static_cast<int>(it - jointNames.begin());
}

Model parseUrdfModel(const std::string& xml, const std::string& source) {
  urdf::ModelInterfaceSharedPtr urdf;
  std::string messages;
  {
    const std::lock_guard<std::mutex> lock(consoleBridgeMutex());
    CapturingHandler handler;
    console_bridge::OutputHandler* previous = console_bridge::getOutputHandler();
    console_bridge::useOutputHandler(&handler);
    try {
      urdf = urdf::parseURDF(xml);
    } catch (const std::exception& e) {
      handler.messages += e.what();
      urdf.reset();
    }
    console_bridge::useOutputHandler(previous);
    messages = handler.messages;
  }
  if (!urdf) {
    // urdfdom does not say where malformed XML breaks: ask TinyXML (the parser urdfdom uses) for the line.
    TiXmlDocument doc;
    doc.Parse(xml.c_str());
    if (doc.Error()) {
      throw ModelError(source + ":" + std::to_string(doc.ErrorRow()) + ":" + std::to_string(doc.ErrorCol()) +
                       ": malformed XML: " + doc.ErrorDesc());
    }
    throw ModelError(source + ": not a valid URDF" + (messages.empty() ? std::string() : ": " + messages));
  }
  return Builder(*urdf, source).build();
}

Model loadUrdfModel(const std::string& path) {
  std::ifstream file(path);
  if (!file) throw ModelError(path + ": cannot open the URDF file (missing or unreadable)");
  std::stringstream text;
  text << file.rdbuf();
  return parseUrdfModel(text.str(), path);
}

}  // namespace robot
