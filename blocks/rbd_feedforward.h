#pragma once
/// @file
/// Feedforward torque of the approximate rigid-body model (the paper's eq. 2).

#include <memory>

#include "blocks/framework/block.h"
#include "blocks/models/inverse_dynamics_model.h"

namespace idlearn {

/// Outputs "tau_rbd" = M_hat(q) qdd_desired + h_hat(q, qdot) from inputs "q", "qdot", "qdd_desired"
/// (all direct feedthrough), with any InverseDynamicsModel.
class RbdFeedforward final : public Block {
 public:
  /// Throws std::invalid_argument for a null model.
  explicit RbdFeedforward(std::shared_ptr<const InverseDynamicsModel> model);
  std::unique_ptr<BlockWorkspace> MakeWorkspace() const override;
  const InverseDynamicsModel& model() const { return *model_; }

 private:
  void CalcTorque(const BlockContext& context, VectorView tau) const;
  std::shared_ptr<const InverseDynamicsModel> model_;
  InputPort q_, qdot_, qdd_desired_;
};

}  // namespace idlearn
