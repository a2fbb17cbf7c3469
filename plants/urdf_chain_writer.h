#pragma once
/// @file
/// Writes a RigidBodyChain as URDF text (the inverse of ReadUrdfChain, e.g. for a fitted model).

#include <string>

#include "solvers/rigid_body_chain.h"

namespace idlearn {

/// A URDF <robot name="robot_name"> of `chain`: a base link without <inertial> (named "base_link", or with
/// underscores prepended if a chain link already has that name), then per joint a revolute, prismatic or
/// (infinite position limits) continuous <joint> with origin xyz = origin_m and rpy of `rotation`
/// (R = Rz(yaw) Ry(pitch) Rx(roll), as URDF), axis, <limit> (lower, upper, velocity, effort) and, when
/// damping or friction is non-zero, <dynamics>; and its link with <inertial>: origin xyz = the COM, rpy 0, the
/// mass and the inertia about the COM in link axes (the upper triangle). Numbers are written in the
/// shortest form that reads back to the same double (std::to_chars), so ReadUrdfChain(WriteUrdfChain(c,
/// c.name), ...) == c up to the rounding of the rpy angles (about 1e-15 in `rotation`; exact for
/// identity rotations). URDF has no gravity: the reader gives the default -9.81 m/s^2 along z, so a chain
/// with another gravity vector does not round-trip it. Names are XML-escaped.
/// Throws std::invalid_argument naming the joint if the chain has no joints, a value is not finite (the
/// position limits may be -inf/+inf together: a continuous joint; a prismatic joint may not) or the
/// rotation is not orthonormal with determinant 1 (to 1e-9).
std::string WriteUrdfChain(const RigidBodyChain& chain, const std::string& robot_name);

}  // namespace idlearn
