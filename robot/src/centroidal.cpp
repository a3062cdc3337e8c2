// Centre of mass, its Jacobian, and the composite rigid-body inertia about the CoM.
#include "internal.hpp"

namespace robot {
namespace {

// subtreeMass[i], subtreeCom[i] (world) of every subtree, and data.com; needs the placements.
void subtreeCentres(const Model& model, Data& data) {
  for (int i = 0; i < model.nbodies(); ++i) {
    const Inertia& I = model.bodies[i].inertia;
    data.subtreeMass[i] = I.m;
    data.subtreeCom[i] = I.m * data.oMi[i].act(I.com());
  }
  for (int i = model.nbodies() - 1; i > 0; --i) {
    const int p = model.bodies[i].parent;
    data.subtreeMass[p] += data.subtreeMass[i];
    data.subtreeCom[p] += data.subtreeCom[i];
    data.subtreeCom[i] /= data.subtreeMass[i];
  }
  data.subtreeCom[0] /= data.subtreeMass[0];
  data.mass = data.subtreeMass[0];
  data.com = data.subtreeCom[0];
}

}  // namespace

const Vector3& centerOfMass(const Model& model, Data& data, const Eigen::Ref<const ConfigVector>& q) {
  detail::placements(model, data, q);
  data.kinematicsLevel = -1;
  Vector3 weighted = Vector3::Zero();
  for (int i = 0; i < model.nbodies(); ++i) {
    const Inertia& I = model.bodies[i].inertia;
    weighted += data.oMi[i].R * I.h + I.m * data.oMi[i].p;
  }
  data.mass = model.mass;
  data.com = weighted / model.mass;
  return data.com;
}

const Matrix3X& jacobianCenterOfMass(const Model& model, Data& data, const Eigen::Ref<const ConfigVector>& q) {
  detail::placements(model, data, q);
  data.kinematicsLevel = -1;
  subtreeCentres(model, data);
  const SE3& oM0 = data.oMi[0];
  data.Jcom.leftCols<3>() = oM0.R;
  data.Jcom.middleCols<3>(3) = -skew(data.com - oM0.p) * oM0.R;
  for (int i = 1; i < model.nbodies(); ++i) {
    const Body& b = model.bodies[i];
    const Vector3 w = data.oMi[i].R * b.axis;
    data.Jcom.col(b.idxV) = (data.subtreeMass[i] / data.mass) * w.cross(data.subtreeCom[i] - data.oMi[i].p);
  }
  return data.Jcom;
}

const Matrix3& centroidalCompositeInertia(const Model& model, Data& data, const Eigen::Ref<const ConfigVector>& q) {
  detail::placements(model, data, q);
  data.kinematicsLevel = -1;
  for (int i = 0; i < model.nbodies(); ++i) data.Ycrb[i] = model.bodies[i].inertia;
  for (int i = model.nbodies() - 1; i > 0; --i) {
    data.Ycrb[model.bodies[i].parent] += data.Ycrb[i].transformedBy(data.liMi[i]);
  }
  const Inertia& Y = data.Ycrb[0];  // whole robot, base frame
  const SE3& oM0 = data.oMi[0];
  data.mass = Y.m;
  data.com = oM0.act(Y.com());
  data.Icom = oM0.R * Y.inertiaAboutCom() * oM0.R.transpose();
  return data.Icom;
}

}  // namespace robot
