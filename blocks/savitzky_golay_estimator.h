#pragma once
/// @file
/// Velocity and acceleration of measured positions by a causal Savitzky-Golay (least-squares polynomial)
/// differentiator, a drop-in replacement for FiniteDifferenceEstimator with less noise.

#include <Eigen/Core>

#include "blocks/motion_estimator.h"

namespace idlearn {

/// From measured positions q[k] (input "q", every `period_sec` = dt) and the previous m - 1 samples held
/// in its state (a ring buffer), fits per joint the least-squares polynomial P of order p to the last m
/// samples q[k-m+1], ..., q[k] (at t_k - (m-1) dt, ..., t_k) and outputs its derivatives
///   "qdot"       = P'(t_k - dt/2)   the velocity half a tick back, where the backward difference
///                                   (q[k] - q[k-1]) / dt estimates it
///   "qdd_actual" = P''(t_k - dt)    the acceleration of tick k-1, as (q[k] - 2 q[k-1] + q[k-2]) / dt^2:
///                                   the explicit one-tick delay of Algorithm 1, line 5
/// Each is a fixed linear filter, sum_i w_i q[k-m+1+i] (weights in velocity_weights() and
/// acceleration_weights(), oldest sample first). Delay: none relative to those evaluation times: for
/// positions that are a polynomial of order <= p in t the outputs are exactly its derivatives at
/// t_k - dt/2 and t_k - dt; for other motions the error is the fit's bias, of the order of the (p+1)-th
/// derivative times ((m-1) dt)^(p+1-d) for derivative d. The evaluation points lie near the newest end of
/// the window, so for large m the noise gain is larger than at the window's centre (which would delay the
/// estimate by (m-1)/2 ticks); FitWeights() computes the weights for any evaluation point.
/// Noise: white position noise of std sigma gives "qdot" the std sigma ||w1||_2 and "qdd_actual"
/// sigma ||w2||_2 (VelocityNoiseGain(), AccelerationNoiseGain()); backward differences give sqrt(2)/dt
/// and sqrt(6)/dt^2. With m = 3 and p = 2 the outputs are the backward differences.
/// Non-finite samples are not filtered (one spoils the next m ticks): put a MeasurementGate in front.
/// Both outputs feed through from "q". Start-up: the history starts at zero (tick 0 sees a step from 0)
/// unless SetInitialMotion() fills it. Each tick costs two dot products of length m per joint and
/// allocates nothing.
class SavitzkyGolayEstimator final : public MotionEstimator {
 public:
  static constexpr int kMinWindowSize = 3;
  static constexpr int kMaxWindowSize = 200;
  static constexpr int kMinPolynomialOrder = 2;  ///< an acceleration needs at least a quadratic
  /// Evaluation points of the outputs, in ticks before the newest sample (t_k - lag dt).
  static constexpr double kVelocityLagTicks = 0.5;
  static constexpr double kAccelerationLagTicks = 1.0;

  /// `num_joints` >= 1, `period_sec` = dt finite and > 0, `window_size` m in [3, 200] samples (the current
  /// one included), `polynomial_order` p in [2, m - 1]. Throws std::invalid_argument naming the parameter,
  /// its allowed range and the value.
  SavitzkyGolayEstimator(int num_joints, double period_sec, int window_size, int polynomial_order);

  /// Fills the history as if the joints had moved with constant acceleration `qdd0` through (q0, qdot0)
  /// at t = 0: q[-j] = q0 - j qdot0 dt + (j dt)^2 qdd0 / 2 for j = 1..m-1 (as
  /// FiniteDifferenceEstimator::SetInitialMotion). Throws std::invalid_argument for vectors not of size
  /// num_joints() or not finite.
  void SetInitialMotion(Context& context, const Eigen::VectorXd& q0, const Eigen::VectorXd& qdot0,
                        const Eigen::VectorXd& qdd0) const override;

  /// Weights w (size `window_size`, oldest sample first) such that sum_i w_i q[k-m+1+i] is the
  /// `derivative`-th time derivative, at t_k - `lag_ticks` dt, of the least-squares polynomial of order
  /// `polynomial_order` through the m samples [units/s^derivative per unit]. Computed by a Householder QR
  /// of the Chebyshev basis on the window scaled to [-1, 1] (well conditioned for every m <= 200; the
  /// weights themselves grow fast as p approaches m, as interpolation on equispaced points does).
  /// Throws std::invalid_argument for parameters outside the constructor's ranges, `derivative` outside
  /// [0, polynomial_order], or a non-finite `lag_ticks`.
  static Eigen::VectorXd FitWeights(int window_size, int polynomial_order, int derivative, double lag_ticks,
                                    double period_sec);

  /// Weights of "qdot" (FitWeights(m, p, 1, kVelocityLagTicks, dt)) [1/s].
  const Eigen::VectorXd& velocity_weights() const { return velocity_weights_; }
  /// Weights of "qdd_actual" (FitWeights(m, p, 2, kAccelerationLagTicks, dt)) [1/s^2].
  const Eigen::VectorXd& acceleration_weights() const { return acceleration_weights_; }
  /// ||w1||_2 [1/s]: std of "qdot" per unit std of white position noise.
  double VelocityNoiseGain() const { return velocity_weights_.norm(); }
  /// ||w2||_2 [1/s^2]: std of "qdd_actual" per unit std of white position noise.
  double AccelerationNoiseGain() const { return acceleration_weights_.norm(); }

  int num_joints() const override { return num_joints_; }
  double period_sec() const { return period_sec_; }
  int window_size() const { return window_size_; }
  int polynomial_order() const { return polynomial_order_; }

 private:
  /// sum_i weights[i] q[k-m+1+i] for every joint, from the ring buffer and the input.
  void Filter(const BlockContext& context, const Eigen::VectorXd& weights, VectorView out) const;
  void CalcVelocity(const BlockContext& context, VectorView out) const;
  void CalcAcceleration(const BlockContext& context, VectorView out) const;
  void Update(const BlockContext& context, DiscreteValues& next) const;

  int num_joints_;
  double period_sec_;
  int window_size_;
  int polynomial_order_;
  Eigen::VectorXd velocity_weights_;
  Eigen::VectorXd acceleration_weights_;
  InputPort q_;
  DiscreteStateIndex history_;  // joint-major: m - 1 slots per joint, the previous samples
  DiscreteStateIndex head_;     // the slot of the oldest sample (overwritten next)
};

}  // namespace idlearn
