// The Solo-12 in Bullet's multibody world, built from robot::Model. Bullet wants every link frame at
// the link's centre of mass with principal axes (diagonal inertia); bodyMcom_[i] maps that frame to the
// model's body frame, and every state crossing this file's boundary is converted with it.
#include "sim/bullet_simulation.hpp"

#include <btBulletDynamicsCommon.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <Eigen/Eigenvalues>
#include <random>
#include <stdexcept>

static_assert(sizeof(btScalar) == sizeof(double), "Bullet must be the double-precision build (-float64)");

namespace sim {

using robot::Matrix3;
using robot::SE3;
using robot::Vector3;

namespace {

btVector3 toBt(const Vector3& v) { return {v.x(), v.y(), v.z()}; }
Vector3 fromBt(const btVector3& v) { return {v.x(), v.y(), v.z()}; }
btQuaternion toBtQuat(const Matrix3& R) {
  const Eigen::Quaterniond q(R);
  return {q.x(), q.y(), q.z(), q.w()};
}
Matrix3 fromBt(const btQuaternion& q) { return Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).toRotationMatrix(); }
btTransform toBt(const SE3& M) { return btTransform(toBtQuat(M.R), toBt(M.p)); }
SE3 fromBt(const btTransform& T) { return {fromBt(T.getRotation()), fromBt(T.getOrigin())}; }

}  // namespace

struct BulletSimulation::Impl {
  robot::Model model;
  SimConfig config;
  double physicsDt;
  double time = 0.0;

  std::unique_ptr<btDefaultCollisionConfiguration> collisionConfig;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::unique_ptr<btMultiBodyConstraintSolver> solver;
  std::unique_ptr<btMultiBodyDynamicsWorld> world;
  std::unique_ptr<btMultiBody> body;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
  std::vector<std::unique_ptr<btMultiBodyJointLimitConstraint>> limits;
  std::unique_ptr<btStaticPlaneShape> groundShape;
  std::unique_ptr<btRigidBody> ground;

  std::vector<SE3> bodyMcom;  // Bullet link frame (CoM, principal axes) in the body frame
  std::array<int, 4> footBody{};
  std::array<Vector3, 4> footCentre{};  // in the Bullet link frame
  robot::JointVector effortLimit;

  robot::JointCommand command;
  robot::SensorData sensors;
  GroundTruth truth;
  std::array<Vector3, 4> impulse{};
  Vector3 imuVelocity = Vector3::Zero(), imuAcceleration = Vector3::Zero();  // world
  std::mt19937 rng;
  std::normal_distribution<double> normal{0.0, 1.0};

  btAlignedObjectArray<btScalar> scratchR;
  btAlignedObjectArray<btVector3> scratchV;
  btAlignedObjectArray<btMatrix3x3> scratchM;
  btAlignedObjectArray<btQuaternion> worldToLocal;
  btAlignedObjectArray<btVector3> localOrigin;

  Impl(const robot::Model& m, const SimConfig& c) : model(m), config(c), rng(static_cast<unsigned>(c.noise.seed)) {
    config.validate();
    physicsDt = config.controlPeriod / config.substeps;
    effortLimit = model.effortLimit;
    buildWorld();
    buildRobot();
    const auto feet = robot::solo12::footFrameIds(model);
    for (int k = 0; k < 4; ++k) {
      const robot::Frame& f = model.frames[feet[k]];
      footBody[k] = f.body;
      footCentre[k] = bodyMcom[f.body].actInv(f.placement.p);
    }
    robot::ConfigVector q = robot::solo12::standingConfiguration(model, config.initialJoints);
    q[2] += config.initialHeight;
    setState(q, robot::TangentVector::Zero(model.nv));
    command = robot::JointCommand();
    updateTruth();
    updateSensors();
  }

  ~Impl() {
    for (auto& l : limits) world->removeMultiBodyConstraint(l.get());
    for (auto& c : colliders) world->removeCollisionObject(c.get());
    world->removeMultiBody(body.get());
    world->removeRigidBody(ground.get());
  }

  void buildWorld() {
    collisionConfig = std::make_unique<btDefaultCollisionConfiguration>();
    dispatcher = std::make_unique<btCollisionDispatcher>(collisionConfig.get());
    broadphase = std::make_unique<btDbvtBroadphase>();
    solver = std::make_unique<btMultiBodyConstraintSolver>();
    world = std::make_unique<btMultiBodyDynamicsWorld>(dispatcher.get(), broadphase.get(), solver.get(),
                                                       collisionConfig.get());
    world->setGravity(toBt(config.gravity));
    world->getSolverInfo().m_numIterations = config.solverIterations;
    world->getSolverInfo().m_leastSquaresResidualThreshold = config.solverResidual;

    groundShape = std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), 0);
    btRigidBody::btRigidBodyConstructionInfo info(0.0, nullptr, groundShape.get());
    ground = std::make_unique<btRigidBody>(info);
    ground->setFriction(config.ground.lateralFriction);
    ground->setRestitution(config.ground.restitution);
    world->addRigidBody(ground.get());
  }

  // Bullet link frame of body i: at the CoM, along the principal axes of inertia.
  static std::pair<SE3, Vector3> principalFrame(const robot::Inertia& inertia) {
    const Eigen::SelfAdjointEigenSolver<Matrix3> eig(inertia.inertiaAboutCom());
    Matrix3 V = eig.eigenvectors();
    if (V.determinant() < 0.0) V.col(2) *= -1.0;
    return {SE3(V, inertia.com()), eig.eigenvalues()};
  }

  // The simulated body's inertia: the model's, plus on the base the unmodelled payload (a point mass).
  robot::Inertia bodyInertia(int i) const {
    robot::Inertia I = model.bodies[i].inertia;
    if (i == 0 && config.payloadMass > 0.0) I += robot::Inertia::FromCom(config.payloadMass, config.payloadPosition, Matrix3::Zero());
    return I;
  }

  void buildRobot() {
    const int n = model.nbodies();
    std::vector<Vector3> principal(n);
    bodyMcom.resize(n);
    for (int i = 0; i < n; ++i) std::tie(bodyMcom[i], principal[i]) = principalFrame(bodyInertia(i));

    body = std::make_unique<btMultiBody>(n - 1, bodyInertia(0).m, toBt(principal[0]), false, false);
    for (int i = 1; i < n; ++i) {
      const robot::Body& b = model.bodies[i];
      const SE3& P = b.placement;
      const SE3& parent = bodyMcom[b.parent];
      const SE3& self = bodyMcom[i];
      const Matrix3 parentRself = parent.R.transpose() * P.R * self.R;  // at q = 0
      body->setupRevolute(i - 1, b.inertia.m, toBt(principal[i]), b.parent - 1, toBtQuat(parentRself.transpose()),
                          toBt(self.R.transpose() * b.axis), toBt(parent.R.transpose() * (P.p - parent.p)),
                          toBt(self.R.transpose() * self.p), true);
    }
    body->finalizeMultiDof();
    body->setLinearDamping(0.0);
    body->setAngularDamping(0.0);
    body->setMaxCoordinateVelocity(1e6);
    body->setUseGyroTerm(true);
    body->setHasSelfCollision(false);
    body->setCanSleep(false);
    world->addMultiBody(body.get());

    for (int i = 0; i < n; ++i) {
      auto compound = std::make_unique<btCompoundShape>();
      for (const robot::CollisionShape& c : model.collisions) {
        if (c.body != i) continue;
        std::unique_ptr<btCollisionShape> shape;
        switch (c.type) {
          case robot::CollisionShape::Type::Sphere: shape = std::make_unique<btSphereShape>(c.size.x()); break;
          case robot::CollisionShape::Type::Box: shape = std::make_unique<btBoxShape>(toBt(c.size / 2.0)); break;
          case robot::CollisionShape::Type::Cylinder:
            shape = std::make_unique<btCylinderShapeZ>(btVector3(c.size.x(), c.size.x(), c.size.z() / 2.0));
            break;
        }
        compound->addChildShape(toBt(bodyMcom[i].inverse() * c.placement), shape.get());
        shapes.push_back(std::move(shape));
      }
      if (compound->getNumChildShapes() == 0) continue;
      auto collider = std::make_unique<btMultiBodyLinkCollider>(body.get(), i - 1);
      collider->setCollisionShape(compound.get());
      collider->setFriction(1.0);     // combined with the ground's by product: the ground's value rules
      collider->setRestitution(1.0);
      world->addCollisionObject(collider.get(), btBroadphaseProxy::DefaultFilter, btBroadphaseProxy::AllFilter);
      if (i == 0) {
        body->setBaseCollider(collider.get());
      } else {
        body->getLink(i - 1).m_collider = collider.get();
      }
      shapes.push_back(std::move(compound));
      colliders.push_back(std::move(collider));
    }

    // Bullet's limit constraints create solver rows only while a limit is violated: free elsewhere.
    for (int j = 0; j < model.njoints(); ++j) {
      if (!std::isfinite(model.lowerPositionLimit[j])) continue;
      limits.push_back(std::make_unique<btMultiBodyJointLimitConstraint>(
          body.get(), j, model.lowerPositionLimit[j], model.upperPositionLimit[j]));
      world->addMultiBodyConstraint(limits.back().get());
    }
  }

  // ---- state conversion ----

  void setState(const robot::ConfigVector& q, const robot::TangentVector& v) {
    setMultiBodyState(q, v);
    body->forwardKinematics(worldToLocal, localOrigin);
    body->updateCollisionObjectWorldTransforms(worldToLocal, localOrigin);
    imuVelocity = imuPointVelocity();
    imuAcceleration.setZero();
  }

  // The multibody's coordinates only (no collision objects): what the dynamics needs.
  void setMultiBodyState(const robot::ConfigVector& q, const robot::TangentVector& v) {
    robot::checkConfiguration(model, q);
    robot::checkTangent(model, v, "velocity");
    const SE3 oM0 = robot::basePlacement(q);
    const SE3 oMb = oM0 * bodyMcom[0];
    body->setBaseWorldTransform(toBt(oMb));
    const Vector3 w = oM0.R * v.segment<3>(3);
    body->setBaseOmega(toBt(w));
    body->setBaseVel(toBt(oM0.R * v.head<3>() + w.cross(oMb.p - oM0.p)));
    for (int j = 0; j < model.njoints(); ++j) {
      body->setJointPos(j, q[7 + j]);
      body->setJointVel(j, v[6 + j]);
    }
  }

  void baseState(SE3& oM0, Vector3& vWorld, Vector3& wWorld) const {
    const SE3 oMb = fromBt(body->getBaseWorldTransform());
    oM0 = oMb * bodyMcom[0].inverse();
    wWorld = fromBt(body->getBaseOmega());
    vWorld = fromBt(body->getBaseVel()) + wWorld.cross(oM0.p - oMb.p);  // velocity of the base origin
  }

  Vector3 imuPointVelocity() const {
    SE3 oM0;
    Vector3 v, w;
    baseState(oM0, v, w);
    return v + w.cross(oM0.R * robot::solo12::kImuPosition);
  }

  void jointState(robot::JointVector& q, robot::JointVector& v) const {
    for (int j = 0; j < robot::kActuatedJoints; ++j) {
      q[j] = body->getJointPos(j);
      v[j] = body->getJointVel(j);
    }
  }

  void updateTruth() {
    SE3 oM0;
    Vector3 v, w;
    baseState(oM0, v, w);
    robot::JointVector qj, vj;
    jointState(qj, vj);
    truth.q = robot::configuration(model, oM0.p, oM0.R, qj);
    truth.v.resize(model.nv);
    truth.v << oM0.R.transpose() * v, oM0.R.transpose() * w, vj;
  }

  void updateSensors() {
    auto noise = [&](double std) { return std > 0.0 ? std * normal(rng) : 0.0; };
    const NoiseConfig& n = config.noise;
    const SE3 oM0 = robot::basePlacement(truth.q);
    sensors.time = time;
    for (int j = 0; j < robot::kActuatedJoints; ++j) {
      sensors.q[j] = truth.q[7 + j] + noise(n.jointPosition);
      sensors.v[j] = truth.v[6 + j] + noise(n.jointVelocity);
    }
    Matrix3 R = oM0.R;
    if (n.orientation > 0.0) R = R * robot::exp3(Vector3(noise(n.orientation), noise(n.orientation), noise(n.orientation)));
    sensors.imuOrientation = Eigen::Quaterniond(R);
    for (int k = 0; k < 3; ++k) {
      sensors.gyro[k] = truth.v[3 + k] + n.gyroBias[k] + noise(n.gyro);
    }
    const Vector3 specificForce = oM0.R.transpose() * (imuAcceleration - config.gravity);
    for (int k = 0; k < 3; ++k) sensors.accelerometer[k] = specificForce[k] + n.accelerometerBias[k] + noise(n.accelerometer);
  }

  // ---- stepping ----

  void applyPushes(double t) {
    for (const PushConfig& p : config.pushes) {
      if (p.duration > 0.0 ? (t >= p.time && t < p.time + p.duration) : (t >= p.time && t < p.time + physicsDt)) {
        body->addBaseForce(toBt(p.duration > 0.0 ? p.force : Vector3(p.impulse / physicsDt)));
      }
    }
  }

  void accumulateContacts() {
    for (int m = 0; m < dispatcher->getNumManifolds(); ++m) {
      btPersistentManifold* manifold = dispatcher->getManifoldByIndexInternal(m);
      const bool groundIsB = manifold->getBody1() == ground.get();
      if (!groundIsB && manifold->getBody0() != ground.get()) continue;
      const auto* link = btMultiBodyLinkCollider::upcast(groundIsB ? manifold->getBody0() : manifold->getBody1());
      if (!link) continue;
      for (int k = 0; k < 4; ++k) {
        if (link->m_link != footBody[k] - 1) continue;
        const Vector3 centre = fromBt(link->getWorldTransform() * toBt(footCentre[k]));
        for (int c = 0; c < manifold->getNumContacts(); ++c) {
          const btManifoldPoint& pt = manifold->getContactPoint(c);
          const Vector3 onRobot = fromBt(groundIsB ? pt.getPositionWorldOnA() : pt.getPositionWorldOnB());
          if ((onRobot - centre).norm() > robot::solo12::kFootRadius + 2e-3) continue;  // the shank, not the foot
          // Impulses act on body A along +normalOnB and the friction directions; on B with the other sign.
          const Vector3 j = fromBt(pt.m_normalWorldOnB * pt.m_appliedImpulse +
                                   pt.m_lateralFrictionDir1 * pt.m_appliedImpulseLateral1 +
                                   pt.m_lateralFrictionDir2 * pt.m_appliedImpulseLateral2);
          impulse[k] += groundIsB ? j : Vector3(-j);
          if (pt.m_appliedImpulse > 0.0 || pt.getDistance() < 1e-4) truth.footContact[k] = true;
        }
      }
    }
  }

  void step(const robot::JointCommand& cmd) {
    robot::checkCommand(cmd);
    command = cmd;
    impulse.fill(Vector3::Zero());
    truth.footContact.fill(false);
    for (int s = 0; s < config.substeps; ++s) {
      robot::JointVector q, v;
      jointState(q, v);
      robot::JointVector tau = robot::pdTorques(command, q, v, effortLimit);
      tau -= config.jointDamping * v;  // motor friction acts after the board's saturation
      for (int j = 0; j < robot::kActuatedJoints; ++j) body->addJointTorque(j, tau[j]);
      truth.torques = tau;
      applyPushes(time);
      const Vector3 before = imuVelocity;
      world->stepSimulation(physicsDt, 0, physicsDt);
      time += physicsDt;
      accumulateContacts();
      imuVelocity = imuPointVelocity();
      imuAcceleration = (imuVelocity - before) / physicsDt;
    }
    for (int k = 0; k < 4; ++k) truth.footForces[k] = impulse[k] / config.controlPeriod;
    updateTruth();
    updateSensors();
  }

  robot::TangentVector bulletForwardDynamics(const robot::ConfigVector& q, const robot::TangentVector& v,
                                             const robot::JointVector& tau) {
    setMultiBodyState(q, v);
    body->clearForcesAndTorques();
    body->addBaseForce(toBt(bodyInertia(0).m * config.gravity));
    for (int i = 1; i < model.nbodies(); ++i) body->addLinkForce(i - 1, toBt(model.bodies[i].inertia.m * config.gravity));
    for (int j = 0; j < robot::kActuatedJoints; ++j) body->addJointTorque(j, tau[j]);
    const int ndof = 6 + body->getNumDofs();
    const Eigen::VectorXd before = Eigen::Map<const Eigen::VectorXd>(body->getVelocityVector(), ndof);
    // With dt = 1 the velocity update is exactly v + q̈ (Bullet's layout: ω̇ world, CoM acceleration world, q̈).
    body->computeAccelerationsArticulatedBodyAlgorithmMultiDof(1.0, scratchR, scratchV, scratchM, false, false, false);
    const Eigen::VectorXd acc = Eigen::Map<const Eigen::VectorXd>(body->getVelocityVector(), ndof) - before;
    body->clearForcesAndTorques();
    setMultiBodyState(q, v);  // undo the velocity update

    const SE3 oM0 = robot::basePlacement(q);
    const Vector3 c0 = bodyMcom[0].p;
    const Vector3 w = v.segment<3>(3), lin = v.head<3>();
    const Vector3 wdot = oM0.R.transpose() * acc.head<3>();
    const Vector3 comAcc = oM0.R.transpose() * acc.segment<3>(3);
    robot::TangentVector a(model.nv);
    a.head<3>() = comAcc - w.cross(lin) - wdot.cross(c0) - w.cross(w.cross(c0));
    a.segment<3>(3) = wdot;
    a.tail(model.njoints()) = acc.tail(model.njoints());
    return a;
  }
};

BulletSimulation::BulletSimulation(const robot::Model& model, const SimConfig& config)
    : impl_(std::make_unique<Impl>(model, config)) {}
BulletSimulation::~BulletSimulation() = default;

const robot::SensorData& BulletSimulation::read() { return impl_->sensors; }
void BulletSimulation::send(const robot::JointCommand& cmd) { impl_->step(cmd); }
double BulletSimulation::controlPeriod() const { return impl_->config.controlPeriod; }
double BulletSimulation::time() const { return impl_->time; }
const GroundTruth& BulletSimulation::groundTruth() const { return impl_->truth; }
const SimConfig& BulletSimulation::config() const { return impl_->config; }
const robot::Model& BulletSimulation::model() const { return impl_->model; }

void BulletSimulation::setState(const robot::ConfigVector& q, const robot::TangentVector& v) {
  impl_->setState(q, v);
  impl_->updateTruth();
  impl_->updateSensors();
}

robot::TangentVector BulletSimulation::forwardDynamics(const robot::ConfigVector& q, const robot::TangentVector& v,
                                                       const robot::JointVector& tau) {
  return impl_->bulletForwardDynamics(q, v, tau);
}

}  // namespace sim
