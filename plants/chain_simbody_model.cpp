#include "plants/chain_simbody_model.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace idlearn {
namespace {

SimTK::Vec3 ToSimTK(const Eigen::Vector3d& v) { return SimTK::Vec3(v.x(), v.y(), v.z()); }

SimTK::Mat33 ToSimTK(const Eigen::Matrix3d& m) {
  SimTK::Mat33 result;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) result(i, j) = m(i, j);
  }
  return result;
}

}  // namespace

std::unique_ptr<SimbodyModel> BuildChainSimbodyModel(const RigidBodyChain& chain, double payload_mass_kg,
                                                     const Eigen::Vector3d& payload_com_m) {
  auto model = std::make_unique<SimbodyModel>();
  SimTK::MobilizedBody parent = model->matter.Ground();
  for (const ChainJoint& joint : chain.joints) {
    const LinkInertia& link = joint.link;
    const SimTK::Vec3 com = ToSimTK(link.com_m);
    // MassProperties takes the inertia about the body origin (see docs of the dependency notes).
    const SimTK::Inertia inertia_about_origin =
        SimTK::Inertia(ToSimTK(link.inertia_com)).shiftFromMassCenter(com, link.mass_kg);
    const SimTK::Body::Rigid body(SimTK::MassProperties(link.mass_kg, com, inertia_about_origin));
    // A Pin turns about, a Slider moves along, the z (x) axis of its frames: R_axis maps that axis onto
    // the joint axis, in the joint frame F (parent side) and in the link frame M = F at q = 0.
    const bool revolute = joint.type == ChainJointType::kRevolute;
    const SimTK::Rotation R_axis(SimTK::UnitVec3(ToSimTK(joint.axis)),
                                 revolute ? SimTK::CoordinateAxis(SimTK::ZAxis) : SimTK::CoordinateAxis(SimTK::XAxis));
    const SimTK::Rotation R_joint(ToSimTK(joint.rotation), true);
    const SimTK::Transform X_PF(R_joint * R_axis, ToSimTK(joint.origin_m));
    const SimTK::Transform X_BM(R_axis, SimTK::Vec3(0));
    if (revolute) {
      parent = SimTK::MobilizedBody::Pin(parent, X_PF, body, X_BM);
    } else {
      parent = SimTK::MobilizedBody::Slider(parent, X_PF, body, X_BM);
    }
  }
  if (payload_mass_kg > 0.0) {
    const SimTK::Vec3 com = ToSimTK(payload_com_m);
    const SimTK::Body::Rigid payload(
        SimTK::MassProperties(payload_mass_kg, com, SimTK::Inertia(com, payload_mass_kg)));  // a point mass
    SimTK::MobilizedBody::Weld(parent, SimTK::Transform(), payload, SimTK::Transform());
  }
  SimTK::Force::Gravity(model->forces, model->matter, ToSimTK(chain.gravity_m_per_s2));
  model->uniform_gravity_m_per_s2 = chain.gravity_m_per_s2;  // the only force element: tree dynamics apply
  return model;
}

}  // namespace idlearn
