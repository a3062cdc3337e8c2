#pragma once
// The immutable kinematic tree of a floating-base robot, built from a URDF by urdfdom.
#include <stdexcept>
#include <string>
#include <vector>

#include "robot/spatial.hpp"

namespace robot {

/// Thrown for any problem with a model file; the message names the file and the problem.
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Revolute joints about a principal axis get a closed-form rotation; any other unit axis is generic.
enum class JointType { Free, RevoluteX, RevoluteY, RevoluteZ, Revolute };

/// One rigid body of the tree and the joint that connects it to its parent.
/// Body 0 is the floating base (free-flyer joint); every other body hangs on one revolute joint.
/// `placement` is the joint frame in the parent body frame at q = 0 (parentMjoint); the body
/// frame coincides with the joint frame (URDF convention). `inertia` is in the body frame and
/// includes every link attached to the body by fixed joints.
struct Body {
  std::string name;       ///< URDF link name
  std::string jointName;  ///< URDF joint name ("root_joint" for the base)
  int parent = -1;        ///< parent body index (-1 for the base)
  JointType type = JointType::Free;
  Vector3 axis = Vector3::Zero();  ///< joint axis in the body frame (unit), revolute only
  SE3 placement;
  bool placementRotated = false;  ///< false when placement.R is the identity (skips a product)
  Inertia inertia;
  int idxQ = 0;  ///< first index of this joint in q
  int idxV = 0;  ///< first index of this joint in v
};

enum class FrameType { Body, Fixed };

/// A named frame rigidly attached to a body: `placement` is bodyMframe.
struct Frame {
  std::string name;
  int body = 0;
  SE3 placement;
  FrameType type = FrameType::Body;
};

/// A collision primitive of the URDF, attached to a body: `placement` is bodyMshape; sphere: size.x =
/// radius; box: size = full edge lengths; cylinder (along the shape's z): size.x = radius, size.z = length (m).
struct CollisionShape {
  enum class Type { Sphere, Box, Cylinder };
  std::string link;  ///< URDF link that declared it
  int body = 0;
  SE3 placement;
  Type type = Type::Sphere;
  Vector3 size = Vector3::Zero();
};

/// A floating-base kinematic tree: the base (body 0, free-flyer) and revolute joints.
/// q = [p_WB (3), quaternion of R_WB (x, y, z, w) (4), joint angles]; v = [linear velocity of the
/// base origin in the base frame (3), angular velocity in the base frame (3), joint rates] (the
/// Pinocchio convention). Joints are numbered depth-first, siblings in the order of their joint
/// names, so the Solo-12 order is FL, FR, HL, HR × HAA, HFE, KFE. Units SI.
/// Never modified by an algorithm: build once, share between threads, one Data per thread.
struct Model {
  std::string name;    ///< robot name from the URDF
  std::string source;  ///< file the model came from (for error messages)
  int nq = 7;
  int nv = 6;
  std::vector<Body> bodies;
  std::vector<Frame> frames;
  std::vector<CollisionShape> collisions;
  std::vector<std::string> jointNames;  ///< actuated joints in q/v order (size nv - 6)
  Eigen::VectorXd lowerPositionLimit, upperPositionLimit, velocityLimit, effortLimit;  ///< nv - 6
  Vector3 gravity = Vector3(0.0, 0.0, -9.81);  ///< m/s², world frame
  double mass = 0.0;                           ///< total mass, kg

  int njoints() const { return nv - 6; }
  int nbodies() const { return static_cast<int>(bodies.size()); }
  /// Index of a frame by name; throws ModelError naming the frame and the file when absent.
  int frameId(const std::string& frameName) const;
  bool hasFrame(const std::string& frameName) const;
  /// Index of an actuated joint (0-based, q index = 7 + j, v index = 6 + j); throws when absent.
  int jointId(const std::string& joint) const;
};

/// Loads a URDF file. Throws ModelError for a missing file, malformed XML, an unsupported joint
/// type (only revolute, continuous and fixed joints are supported below the floating base), a
/// link without inertia, several root links, or non-physical inertial values.
Model loadUrdfModel(const std::string& path);
/// The same from a URDF text; `source` names it in error messages.
Model parseUrdfModel(const std::string& xml, const std::string& source = "<string>");

}  // namespace robot
