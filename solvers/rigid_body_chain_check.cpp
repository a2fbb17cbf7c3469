#include "solvers/rigid_body_chain_check.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>
#include <string>

namespace idlearn {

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

}  // namespace idlearn
