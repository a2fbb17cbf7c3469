#pragma once
/// @file
/// A serial robot arm (a RigidBodyChain, e.g. read from URDF) as a Simbody plant block, with optional
/// per-joint friction (the "true arm" friction the rigid-body model does not know) and an optional
/// payload attached to the flange at a set time.

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "plants/joint_friction.h"
#include "plants/simbody_plant.h"
#include "solvers/rigid_body_chain.h"

namespace idlearn {

/// The arm of a RigidBodyChain: the base fixed to the world, one pin (revolute) or slider (prismatic)
/// mobilizer per joint at the joint's origin and axis, each link's mass, COM and inertia, and gravity
/// along the chain's gravity vector. q (rad or m) and qdot are the chain's joint coordinates in order;
/// tau (N m or N) is applied at the joints, minus the friction f(qdot) if given:
/// M(q) qdd + h(q, qdot) = tau - f(qdot). Ports and state as SimbodyPlant ("tau" in, "q", "qdot" out).
/// The URDF fields ChainJoint::damping/friction and the limits are not applied (give friction in Params).
class ChainPlant final : public SimbodyPlant {
 public:
  /// A point mass attached rigidly to the flange (the last link's frame) from `attach_time_sec` on.
  struct Payload {
    double mass_kg = 1.0;                             ///< kg, finite and > 0
    Eigen::Vector3d com_m = Eigen::Vector3d::Zero();  ///< m, in the last link's frame, finite
    double attach_time_sec = 0.0;                     ///< s, finite (Context time >= it: attached)
  };
  struct Params {
    /// Per-joint friction coefficients (exactly num_joints() sets), or empty for a frictionless arm.
    /// KukaLwr4JointFriction() (plants/kuka_lwr4_model.h) gives the KUKA LWR 4+ defaults.
    std::vector<JointFriction::Params> friction;
    std::optional<Payload> payload;  ///< none by default
  };

  /// A frictionless arm without payload. Throws as the constructor below.
  explicit ChainPlant(const RigidBodyChain& chain);
  /// Builds the Simbody systems (the arm, and with a payload the arm with the payload welded to its
  /// flange; the plant switches at attach_time_sec, nothing is re-realized per call). Throws
  /// std::invalid_argument naming the field if the chain is invalid (no joints, a non-unit axis, a link
  /// mass <= 0, an inertia that is not symmetric positive definite, non-finite values), the friction list
  /// is neither empty nor of num_joints() entries or holds invalid coefficients, or the payload's mass is
  /// not > 0 or a value is not finite.
  ChainPlant(const RigidBodyChain& chain, const Params& params);

  const RigidBodyChain& chain() const { return chain_; }
  const Params& params() const { return params_; }
  int num_joints() const { return chain_.num_joints(); }

 private:
  RigidBodyChain chain_;
  Params params_;
};

}  // namespace idlearn
