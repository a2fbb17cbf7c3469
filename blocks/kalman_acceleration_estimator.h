#pragma once
/// @file
/// Velocity and acceleration of measured positions by a steady-state Kalman filter (and its lag-one
/// smoother) on a constant-acceleration model, a drop-in replacement for FiniteDifferenceEstimator.

#include <Eigen/Core>
#include <cstdint>

#include "blocks/motion_estimator.h"

namespace idlearn {

/// One Kalman filter per joint on the model x = [q, qdot, qdd], driven by white jerk of spectral density
/// S = `jerk_psd` [units^2/s^5] and discretised exactly over dt = `period_sec`:
///   x(t_k) = F x(t_{k-1}) + w,  F = [1 dt dt^2/2; 0 1 dt; 0 0 1],
///   Q = Cov(w) = S [dt^5/20 dt^4/8 dt^3/6; dt^4/8 dt^3/3 dt^2/2; dt^3/6 dt^2/2 dt],
/// measuring q[k] (input "q") with noise variance R = `measurement_std`^2. The constructor solves the
/// discrete Riccati equation (structure-preserving doubling on the model scaled by dt and sigma, which
/// depends only on S dt^5 / sigma^2) for the steady-state gain K, so each tick is a fixed update per joint:
///   predicted x- = F x[k-1|k-1],  innovation e = q[k] - x-_0,  filtered x[k|k] = x- + K e,
/// and the lag-one smoother x[k-1|k] = x[k-1|k-1] + J K e with J = P F^T P-^-1 (P, P-: the steady
/// filtered and predicted covariances). Outputs (both feed through from "q"):
///   "qdot"       = x[k|k]_1, the filtered velocity at t_k (no delay: backward differences give the
///                  velocity at t_k - dt/2);
///   "qdd_actual" = x[k-1|k]_2, the smoothed acceleration at t_k - dt given the samples up to q[k]: the
///                  acceleration of tick k-1, the explicit one-tick delay of Algorithm 1, line 5, as
///                  FiniteDifferenceEstimator has it (its error variance is that of the smoother,
///                  lag_one_covariance()(2, 2), below the filter's steady_state_covariance()(2, 2)).
/// For motion of constant acceleration the model is exact: once the initial error has decayed (a few
/// filter time constants, about (S dt^5 / sigma^2)^(-1/6) ticks each) both outputs are exact.
/// Initial state: zero (tick 0 sees a step from 0), or the motion SetInitialMotion() sets; in either case
/// with the steady-state covariance, so the fixed gain is the optimal one from the first tick.
/// A sample with a non-finite entry is skipped as a whole (every joint predicts only: x[k|k] = x-,
/// x[k-1|k] = x[k-1|k-1]), counted once per tick in RejectedSamples(), and never ingested.
/// Each tick allocates nothing.
class KalmanAccelerationEstimator final : public MotionEstimator {
 public:
  /// `num_joints` >= 1, `period_sec` = dt finite and > 0 [s], `measurement_std` finite and > 0 [units],
  /// `jerk_psd` finite and > 0 [units^2/s^5]. Throws std::invalid_argument naming the parameter, its
  /// allowed range and the value, or naming both noise parameters if their ratio is so extreme that the
  /// Riccati equation has no finite solution in double precision.
  KalmanAccelerationEstimator(int num_joints, double period_sec, double measurement_std, double jerk_psd);

  /// Sets every joint's state as if it had moved with constant acceleration `qdd0` through (q0, qdot0) at
  /// t = 0: x[-1|-1] = F^-1 [q0, qdot0, qdd0], so tick 0 predicts exactly (q0, qdot0, qdd0). Throws
  /// std::invalid_argument for vectors not of size num_joints() or not finite.
  void SetInitialMotion(Context& context, const Eigen::VectorXd& q0, const Eigen::VectorXd& qdot0,
                        const Eigen::VectorXd& qdd0) const override;

  /// Ticks whose sample had a non-finite entry (skipped: predict only), once per tick.
  std::int64_t RejectedSamples(const Context& context) const;

  /// Steady-state Kalman gain K = P- H^T / (H P- H^T + R) [1, 1/s, 1/s^2], H = [1 0 0].
  const Eigen::Vector3d& steady_state_gain() const { return gain_; }
  /// Gain of the lag-one smoother, J K (x[k-1|k] = x[k-1|k-1] + J K e) [1, 1/s, 1/s^2].
  const Eigen::Vector3d& lag_one_gain() const { return lag_one_gain_; }
  /// Steady-state covariance of the filtered state x[k|k] (the initial covariance too).
  const Eigen::Matrix3d& steady_state_covariance() const { return covariance_; }
  /// Steady-state covariance of the predicted state x- = F x[k-1|k-1].
  const Eigen::Matrix3d& predicted_covariance() const { return predicted_covariance_; }
  /// Steady-state covariance of the smoothed state x[k-1|k]: P + J (P - P-) J^T.
  const Eigen::Matrix3d& lag_one_covariance() const { return lag_one_covariance_; }
  /// The transition F over one period.
  const Eigen::Matrix3d& transition() const { return transition_; }
  /// The covariance Q of the discretised white jerk over one period.
  const Eigen::Matrix3d& process_covariance() const { return process_covariance_; }

  int num_joints() const override { return num_joints_; }
  double period_sec() const { return period_sec_; }
  double measurement_std() const { return measurement_std_; }
  double jerk_psd() const { return jerk_psd_; }

 private:
  /// Whether every entry of this tick's sample is finite (else the tick predicts only).
  bool SampleFinite(const BlockContext& context) const;
  void CalcVelocity(const BlockContext& context, VectorView out) const;
  void CalcAcceleration(const BlockContext& context, VectorView out) const;
  void Update(const BlockContext& context, DiscreteValues& next) const;

  int num_joints_;
  double period_sec_;
  double measurement_std_;
  double jerk_psd_;
  Eigen::Matrix3d transition_;
  Eigen::Matrix3d process_covariance_;
  Eigen::Vector3d gain_;
  Eigen::Vector3d lag_one_gain_;
  Eigen::Matrix3d covariance_;
  Eigen::Matrix3d predicted_covariance_;
  Eigen::Matrix3d lag_one_covariance_;
  InputPort q_;
  DiscreteStateIndex state_;  // x[k-1|k-1], joint-major: q, qdot, qdd of joint 0, then joint 1, ...
  DiscreteStateIndex rejected_samples_;
};

}  // namespace idlearn
