#pragma once
/// @file
/// Recursive Newton-Euler inverse dynamics of a fixed-base RigidBodyChain, allocation-free given the
/// per-link scratch: the motion of every link (outward pass) and the joint torques (inward pass).
/// Conventions as solvers/rigid_body_regressor.h (joint i moves link i + 1; gravity in the base frame).

#include <Eigen/Core>
#include <vector>

#include "solvers/rigid_body_chain.h"

namespace idlearn {

/// Pose and motion of one link, all vectors in the link's own frame.
struct LinkMotion {
  Eigen::Matrix3d rotation_in_parent;    ///< the link frame's axes in parent coordinates
  Eigen::Vector3d origin_in_parent;      ///< the link frame's origin in parent coordinates [m]
  Eigen::Vector3d angular_velocity;      ///< [rad/s]
  Eigen::Vector3d angular_acceleration;  ///< [rad/s^2]
  Eigen::Vector3d origin_acceleration;   ///< classical acceleration of the origin minus gravity [m/s^2]
  Eigen::Vector3d axis;                  ///< the joint axis in link coordinates
  bool revolute = true;
};

/// Outward pass: every link's pose relative to its parent, velocity and acceleration at (q, qdot, qdd).
/// Gravity enters as an upward acceleration -g of the base, so the link accelerations carry it. `motion` is
/// resized to n entries (allocation-free when it already has them). Axes must be unit vectors. Throws
/// std::invalid_argument, prefixed by `caller`, if q, qdot, qdd do not have n entries.
void PropagateLinkMotion(const RigidBodyChain& chain, const Eigen::Ref<const Eigen::VectorXd>& q,
                         const Eigen::Ref<const Eigen::VectorXd>& qdot, const Eigen::Ref<const Eigen::VectorXd>& qdd,
                         std::vector<LinkMotion>& motion, const char* caller);

/// Joint torques tau (n) at (q, qdot, qdd) from the chain's LinkInertia values: PropagateLinkMotion, then the
/// Newton and Euler equations about each centre of mass with the moments carried to the joint origins, from
/// the tip inward. Any finite inertia values are accepted. Allocation-free when `motion` has n entries.
/// Throws std::invalid_argument, prefixed by `caller`, if q, qdot, qdd or tau do not have n entries.
void CalcNewtonEulerTorque(const RigidBodyChain& chain, const Eigen::Ref<const Eigen::VectorXd>& q,
                           const Eigen::Ref<const Eigen::VectorXd>& qdot, const Eigen::Ref<const Eigen::VectorXd>& qdd,
                           std::vector<LinkMotion>& motion, Eigen::Ref<Eigen::VectorXd> tau, const char* caller);

}  // namespace idlearn
