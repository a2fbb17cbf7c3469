#include "plants/chain_simbody_model.h"

#include <Eigen/Eigenvalues>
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

void CheckRigidBodyChain(const RigidBodyChain& chain, const char* who) {
  const auto fail = [who](const std::string& what) { throw std::invalid_argument(std::string(who) + ": " + what); };
  if (chain.joints.empty()) fail("the chain '" + chain.name + "' has no joints (needs >= 1)");
  if (!chain.gravity_m_per_s2.allFinite()) fail("the chain's gravity_m_per_s2 must be finite");
  for (const ChainJoint& joint : chain.joints) {
    const std::string what = "joint '" + joint.name + "' ";
    if (!joint.origin_m.allFinite()) fail(what + "has a non-finite origin_m");
    if (!joint.rotation.allFinite() ||
        !(joint.rotation.transpose() * joint.rotation).isApprox(Eigen::Matrix3d::Identity(), 1e-9) ||
        !(joint.rotation.determinant() > 0.0)) {
      fail(what + "has a rotation that is not a proper orthonormal matrix");
    }
    if (!joint.axis.allFinite() || !(std::abs(joint.axis.norm() - 1.0) <= 1e-6)) {
      fail(what + "has an axis of norm " + std::to_string(joint.axis.norm()) + " (needs a unit vector)");
    }
    const LinkInertia& link = joint.link;
    if (!(link.mass_kg > 0.0) || !std::isfinite(link.mass_kg)) {
      fail(what + "moves link '" + joint.link_name + "' of mass " + std::to_string(link.mass_kg) +
           " (needs a finite mass > 0 kg)");
    }
    if (!link.com_m.allFinite()) fail(what + "moves link '" + joint.link_name + "' with a non-finite com_m");
    const bool symmetric = link.inertia_com.allFinite() && link.inertia_com.isApprox(link.inertia_com.transpose());
    if (!symmetric || !(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(link.inertia_com).eigenvalues()[0] > 0.0)) {
      fail(what + "moves link '" + joint.link_name + "' whose inertia_com is not symmetric positive definite");
    }
  }
}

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
