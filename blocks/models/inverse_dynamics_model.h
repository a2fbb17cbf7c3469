#pragma once
/// @file
/// The approximate rigid-body model tau = M_hat(q) qdd + h_hat(q, qdot) used by the controller.

#include <Eigen/Core>
#include <memory>

#include "blocks/framework/block_workspace.h"

namespace idlearn {

/// An approximate inverse-dynamics model (the paper's eq. 1-2 with estimated M_hat, h_hat).
/// Implementations are immutable; per-Context scratch goes in the workspace they create.
class InverseDynamicsModel {
 public:
  virtual ~InverseDynamicsModel() = default;
  virtual int num_joints() const = 0;
  /// Scratch memory for one Context (default: none).
  virtual std::unique_ptr<BlockWorkspace> MakeWorkspace() const { return nullptr; }
  /// Writes tau = M_hat(q) qdd + h_hat(q, qdot) [N or N m]; must not allocate.
  virtual void CalcTorque(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qdot,
                          const Eigen::Ref<const Eigen::VectorXd>& qdd, Eigen::Ref<Eigen::VectorXd> tau,
                          BlockWorkspace* workspace) const = 0;
  /// The 5-argument CalcTorque in a temporary workspace from MakeWorkspace(): allocates (tools and tests).
  /// Derived classes bring it into scope with `using InverseDynamicsModel::CalcTorque;`.
  Eigen::VectorXd CalcTorque(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qdot,
                             const Eigen::Ref<const Eigen::VectorXd>& qdd) const;
};

}  // namespace idlearn
