#pragma once
/// @file
/// Reads a serial robot from URDF text into a RigidBodyChain (urdfdom is used only in the .cpp).

#include <string>

#include "solvers/rigid_body_chain.h"

namespace idlearn {

/// Parses `urdf_text` (a URDF <robot> document) into a RigidBodyChain; `source` (a file name, or a label
/// such as "kuka_lwr4") only names the document in error messages.
///
/// Supported: one serial chain from the root link (fixed to the world; its inertia is ignored) through
/// revolute, continuous and prismatic joints, with fixed joints anywhere. A fixed joint's child link is
/// merged into the moving link before it (mass, COM and the inertia shifted by the parallel-axis theorem
/// and rotated into that link's frame) and its transform is folded into the origin of the next moving
/// joint; fixed links after the last moving joint (flange, tool frames) are merged into the last link.
/// A continuous joint is a revolute joint without position limits (position_lower/upper = -inf/+inf).
/// Per joint: origin, axis, <limit> (lower, upper, velocity, effort; 0 when absent) and <dynamics>
/// (damping, friction; 0 when absent). An <inertial> origin rotation is applied to the inertia tensor.
/// The chain's name is the robot's name; gravity is the default -9.81 m/s^2 along the root's z.
///
/// Throws std::invalid_argument naming `source` and the offending element if the text is not a
/// parsable URDF (with urdfdom's message: XML errors, a revolute/prismatic joint without <limit>, a
/// kinematic loop or a link with two parent joints), a link has two or more child joints (a branch),
/// a joint is floating or planar, a joint has <mimic>, an axis is zero or not a unit vector
/// (|norm - 1| > 1e-6), a moving link has no <inertial>, mass <= 0, or an inertia that is not positive
/// definite or violates the triangle inequality (also checked for the merged links, and for every
/// <inertial> on a fixed link except an all-zero one), or the chain has no moving joint.
RigidBodyChain ReadUrdfChain(const std::string& urdf_text, const std::string& source);

/// Reads the file at `path` and parses it with ReadUrdfChain(text, path). Throws std::invalid_argument
/// naming the path if it cannot be read, and as ReadUrdfChain otherwise.
RigidBodyChain ReadUrdfChainFile(const std::string& path);

}  // namespace idlearn
