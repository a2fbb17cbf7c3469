#pragma once
/// @file
/// Velocity and acceleration of measured positions by backward differences (Algorithm 1, line 5).

#include <Eigen/Core>

#include "blocks/motion_estimator.h"

namespace idlearn {

/// From measured positions q[k] (input "q", every `period_sec`) and the two previous samples held in
/// its state, outputs
///   "qdot"       = (q[k] - q[k-1]) / dt                      (exact velocity at t_k - dt/2 for quadratics)
///   "qdd_actual" = (q[k] - 2 q[k-1] + q[k-2]) / dt^2          (exact acceleration for quadratics)
/// The acceleration that the torque applied over [t_{k-1}, t_k] produced is only measurable at t_k:
/// "qdd_actual" at tick k is the actual acceleration of tick k-1 (the explicit one-tick delay of
/// Algorithm 1, line 5: qdd_a^t is computed from q^{t+1}). Both outputs feed through from "q".
/// Start-up: set the history with SetInitialMotion() so tick 0 sees the true initial motion instead of
/// a step from zero.
class FiniteDifferenceEstimator final : public MotionEstimator {
 public:
  /// `num_joints` >= 1, `period_sec` > 0 (the sample period dt).
  FiniteDifferenceEstimator(int num_joints, double period_sec);

  /// Fills the history as if the joints had moved with constant acceleration `qdd0` through (q0, qdot0)
  /// at t = 0: q[-1] = q0 - qdot0 dt + qdd0 dt^2 / 2, q[-2] = q0 - 2 qdot0 dt + 2 qdd0 dt^2.
  void SetInitialMotion(Context& context, const Eigen::VectorXd& q0, const Eigen::VectorXd& qdot0,
                        const Eigen::VectorXd& qdd0) const override;

  int num_joints() const override { return num_joints_; }
  double period_sec() const { return period_sec_; }

 private:
  void CalcVelocity(const BlockContext& context, VectorView out) const;
  void CalcAcceleration(const BlockContext& context, VectorView out) const;
  void Update(const BlockContext& context, DiscreteValues& next) const;

  int num_joints_;
  double period_sec_;
  InputPort q_;
  DiscreteStateIndex previous_;         // q[k-1]
  DiscreteStateIndex before_previous_;  // q[k-2]
};

}  // namespace idlearn
