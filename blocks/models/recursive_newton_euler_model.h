#pragma once
/// @file
/// The rigid-body inverse dynamics of a RigidBodyChain by recursive Newton-Euler on fixed-size vectors
/// (solvers/newton_euler.h): the same tau as the Simbody-based ChainInverseDynamicsModel, without Simbody.

#include <Eigen/Core>
#include <memory>

#include "blocks/models/inverse_dynamics_model.h"
#include "solvers/rigid_body_chain.h"

namespace idlearn {

/// tau = M(q) qdd + h(q, qdot) of a RigidBodyChain (h = Coriolis/centrifugal + the chain's gravity; no
/// friction, no payload) by one outward pass (link velocities and accelerations, gravity as an upward
/// acceleration of the base) and one inward pass (link forces and moments projected on the joint axes).
/// Units per joint as ChainInverseDynamicsModel: rad, rad/s, rad/s^2, N m (revolute) or m, m/s, m/s^2, N
/// (prismatic). The model holds the chain (constants); the per-link motion lives in the workspace that
/// MakeWorkspace() preallocates, so CalcTorque allocates nothing. Immutable; thread-safe with one
/// workspace per thread.
class RecursiveNewtonEulerModel final : public InverseDynamicsModel {
 public:
  /// Keeps a copy of `chain`. Throws std::invalid_argument naming the joint if the chain is invalid (see
  /// CheckRigidBodyChain: no joints, a non-unit axis, a link mass <= 0, an inertia that is not symmetric
  /// positive definite, non-finite values).
  explicit RecursiveNewtonEulerModel(const RigidBodyChain& chain);

  using InverseDynamicsModel::CalcTorque;  // the allocating overload for tools and tests

  int num_joints() const override { return chain_.num_joints(); }
  const RigidBodyChain& chain() const { return chain_; }

  /// The motion of every link, sized for num_joints().
  std::unique_ptr<BlockWorkspace> MakeWorkspace() const override;
  /// Writes tau = M(q) qdd + h(q, qdot). Allocation-free. Throws std::invalid_argument on a size mismatch
  /// or a workspace that does not come from this model's MakeWorkspace().
  void CalcTorque(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qdot,
                  const Eigen::Ref<const Eigen::VectorXd>& qdd, Eigen::Ref<Eigen::VectorXd> tau,
                  BlockWorkspace* workspace) const override;

 private:
  RigidBodyChain chain_;
};

}  // namespace idlearn
