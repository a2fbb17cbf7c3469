#pragma once
/// @file
/// Inverse dynamics of a fixed-base RigidBodyChain in the regressor form tau = Y(q, qdot, qdd) pi, where pi
/// stacks the standard inertial parameters of every link, and the same inverse dynamics computed by recursive
/// Newton-Euler directly from the LinkInertia values (solvers/newton_euler.h: a second method, and the cheaper
/// one for one torque).
/// Pure Eigen; no framework types.
///
/// Conventions used throughout:
/// - Joint i (0-based) moves link i+1 relative to its parent (link i; link 0 is the base, fixed to the world).
///   The child frame is X_parent_child(q) = [rotation, origin_m] * motion(axis, q): a revolute joint rotates by
///   q about `axis` (right-hand rule), a prismatic joint translates by q along `axis`; `axis` is a unit vector
///   in the joint frame (for either type it has the same coordinates in the child link frame).
/// - q, qdot, qdd, tau have one entry per joint, in chain order; tau is the generalized force the joint must
///   apply [N m for revolute, N for prismatic] to produce qdd at (q, qdot) under the chain's gravity (given in
///   the base frame), with no friction, no damping and no external load.
/// - The inertial parameters of one link, in this order (the "standard" or "barycentric" parameters):
///     pi_link = (m, m c_x, m c_y, m c_z, I_xx, I_xy, I_xz, I_yy, I_yz, I_zz)
///   m [kg]; c [m] the centre of mass in the link frame; I [kg m^2] the rotational inertia about the LINK FRAME
///   ORIGIN in link-frame axes, I = I_com + m (c^T c E - c c^T) (parallel axis), with I_xy = I(0, 1) etc. the
///   tensor's entries (not the negated products of inertia). pi = (pi_link of link 1, ..., pi_link of link n),
///   10 n entries, link i's at offset 10 (i - 1).

#include <Eigen/Core>
#include <vector>

#include "solvers/rigid_body_chain.h"

namespace idlearn {

/// Number of standard inertial parameters of one rigid link.
inline constexpr int kInertialParametersPerLink = 10;

/// The 10 standard inertial parameters of one link, in the order of this file's conventions.
using LinkInertialParameters = Eigen::Matrix<double, kInertialParametersPerLink, 1>;

/// pi_link of `link` (see the file comment). Reads the upper triangle of `inertia_com` (assumed symmetric).
LinkInertialParameters InertialParameters(const LinkInertia& link);

/// The inverse of InertialParameters: c = h / m, I_com = I_origin - m (c^T c E - c c^T) (symmetric).
/// Throws std::invalid_argument if the mass is not finite and > 0 (the centre of mass is then undefined).
LinkInertia ToLinkInertia(const LinkInertialParameters& parameters);

/// pi of the whole chain: InertialParameters of every joint's child link, stacked (10 n entries).
Eigen::VectorXd InertialParameterVector(const RigidBodyChain& chain);

/// The inverse of InertialParameterVector: one LinkInertia per link. Throws std::invalid_argument if the size of
/// `parameters` is not a multiple of 10, or (naming the link's 0-based index) as ToLinkInertia.
std::vector<LinkInertia> ToLinkInertias(const Eigen::Ref<const Eigen::VectorXd>& parameters);

/// A copy of `chain` whose links carry the inertial parameters `parameters` (10 n entries, as
/// InertialParameterVector). Throws std::invalid_argument on a size mismatch or as ToLinkInertias.
RigidBodyChain WithInertialParameters(const RigidBodyChain& chain, const Eigen::Ref<const Eigen::VectorXd>& parameters);

/// The 4 x 4 pseudo-inertia J = [[Sigma, h], [h^T, m]] of `link` about its link frame origin, with h = m c and
/// Sigma = integral of r r^T dm = 0.5 tr(I) E - I (I about the origin) [kg, kg m, kg m^2]. A link is physically
/// consistent (some positive mass density realises it) exactly when J is positive definite.
Eigen::Matrix4d PseudoInertia(const LinkInertia& link);

/// True if `link` is physically consistent: finite, m > 0, `inertia_com` symmetric (to 1e-12 of its largest
/// entry) and positive definite with principal moments satisfying the strict triangle inequality
/// (I_a + I_b > I_c), i.e. its pseudo-inertia is positive definite.
bool IsPhysicallyConsistent(const LinkInertia& link);

/// Writes the regressor Y (n x 10 n) with tau = Y pi at (q, qdot, qdd) for the kinematics and gravity of `chain`
/// (its link inertias are not read). Column 10 (i - 1) + k of Y is d tau / d pi_link_i(k). Y is upper block
/// triangular: a joint's torque does not depend on the links before it. Axes must be unit vectors.
/// Allocates O(n) scratch. Throws std::invalid_argument if q, qdot, qdd do not have n entries or Y is not
/// n x 10 n.
void CalcRegressor(const RigidBodyChain& chain, const Eigen::Ref<const Eigen::VectorXd>& q,
                   const Eigen::Ref<const Eigen::VectorXd>& qdot, const Eigen::Ref<const Eigen::VectorXd>& qdd,
                   Eigen::Ref<Eigen::MatrixXd> regressor);

/// The regressor as a new n x 10 n matrix (see the overload writing into a given matrix).
Eigen::MatrixXd CalcRegressor(const RigidBodyChain& chain, const Eigen::Ref<const Eigen::VectorXd>& q,
                              const Eigen::Ref<const Eigen::VectorXd>& qdot,
                              const Eigen::Ref<const Eigen::VectorXd>& qdd);

/// Joint torques tau (n) at (q, qdot, qdd) by recursive Newton-Euler from the chain's LinkInertia values
/// (Newton and Euler equations about each centre of mass, moments carried to the joint origins). Any finite
/// inertia values are accepted (consistency is not required). Allocates O(n) scratch. Throws
/// std::invalid_argument if q, qdot, qdd do not have n entries.
Eigen::VectorXd CalcInverseDynamics(const RigidBodyChain& chain, const Eigen::Ref<const Eigen::VectorXd>& q,
                                    const Eigen::Ref<const Eigen::VectorXd>& qdot,
                                    const Eigen::Ref<const Eigen::VectorXd>& qdd);

}  // namespace idlearn
