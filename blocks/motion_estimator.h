#pragma once
/// @file
/// The interface the controller's velocity and acceleration estimators share.

#include <Eigen/Core>

#include "blocks/framework/block.h"
#include "blocks/framework/context.h"

namespace idlearn {

/// A block that estimates joint velocities and accelerations from measured positions: input "q"
/// (num_joints positions every period), outputs "qdot" and "qdd_actual" (num_joints each, feeding through
/// from "q"), "qdd_actual" at tick k being the acceleration of tick k-1 (the explicit one-tick delay of
/// Algorithm 1, line 5). The implementations (FiniteDifferenceEstimator, the paper's; SavitzkyGolayEstimator;
/// KalmanAccelerationEstimator) can replace each other in a diagram; docs/estimators.md compares them.
class MotionEstimator : public Block {
 public:
  /// Sets the estimator's history or state as if the joints had moved with constant acceleration `qdd0`
  /// through (q0, qdot0) at t = 0, so tick 0 sees the true initial motion instead of a step from zero.
  /// Throws std::invalid_argument for vectors not of size num_joints().
  virtual void SetInitialMotion(Context& context, const Eigen::VectorXd& q0, const Eigen::VectorXd& qdot0,
                                const Eigen::VectorXd& qdd0) const = 0;
  /// Joints estimated.
  virtual int num_joints() const = 0;
};

}  // namespace idlearn
