#pragma once
/// @file
/// The policy pi(q, qdot) of Algorithm 1, line 1, for tracking a reference trajectory.

#include "blocks/framework/block.h"

namespace idlearn {

/// Desired acceleration for tracking (q_ref, qdot_ref, qdd_ref) from the measured state (q, qdot):
///   qdd_desired = qdd_ref + kp (q_ref - q) + kd (qdot_ref - qdot)
/// Gains in 1/s^2 and 1/s; kp = kd = 0 is pure feedforward of the reference acceleration.
/// Inputs "q_ref", "qdot_ref", "qdd_ref", "q", "qdot"; output "qdd_desired" (direct feedthrough).
class TrackingPolicy final : public Block {
 public:
  /// Throws std::invalid_argument for negative or non-finite gains.
  TrackingPolicy(int num_joints, double kp, double kd);

 private:
  void CalcDesiredAcceleration(const BlockContext& context, VectorView out) const;
  double kp_, kd_;
  InputPort q_ref_, qdot_ref_, qdd_ref_, q_, qdot_;
};

}  // namespace idlearn
