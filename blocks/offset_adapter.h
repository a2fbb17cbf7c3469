#pragma once
/// @file
/// The adaptive torque offset w of the CONST controller (the paper's eq. 8).

#include <Eigen/Core>
#include <memory>

#include "blocks/framework/block.h"
#include "blocks/models/inverse_dynamics_model.h"

namespace idlearn {

/// Online gradient descent on the acceleration error (eq. 7-8) with exponential smoothing:
///   raw offset       r[k] = r[k-1] + eta * (qdd_d[k-1] - qdd_a[k-1])
///   applied offset   w[k] = (1 - beta) * w[k-1] + beta * r[k]          (beta = smoothing, 1 = none)
/// where qdd_a[k-1] is the actual acceleration of the previous tick (input "qdd_actual", from the
/// finite-difference estimator) and qdd_d[k-1] the desired acceleration of that tick (held in the state).
/// Output "w" [N or N m] feeds through from "qdd_actual" only. A tick whose accelerations are not finite
/// leaves r and w unchanged and is counted in RejectedSamples().
///
/// Trusted samples only (option `reads_sample_trusted`, off by default): adds the input "sample_trusted"
/// (1 value, e.g. MeasurementGate's output of that name), read with "qdd_actual" of the same tick, which
/// "w" then also feeds through from. A tick whose "sample_trusted" is not > 0.5 (0, or NaN) is not learned
/// from: r and w keep their values (the accelerations are not read, so a non-finite one is not counted as
/// rejected) and the tick is counted in UntrustedSamples(); the desired acceleration of that tick is still
/// stored for the next. w is then the same as if the tick's acceleration error had never been presented.
/// Caution: where w is the loop's only feedback (no policy gains), w = eta / dt (v_d - v) + const with
/// beta = 1, and a skipped tick leaves a lasting velocity error; see docs/measurement_gate.md.
///
/// Scheduled learning rate (option `reads_learning_rate`, off by default): adds the input "learning_rate"
/// (one eta per joint, e.g. LearningRateSchedule's output of that name), used in place of the constant eta
/// in the step of the same tick; "w" then also feeds through from it. A tick whose scheduled eta is not
/// finite and >= 0 is rejected like a non-finite acceleration (r and w kept, counted in RejectedSamples()).
///
/// Inertia-weighted step (an option beyond the paper): with a step model, the raw step is
///   r[k] = r[k-1] + eta * M_hat(q[k-1]) (qdd_d[k-1] - qdd_a[k-1]),
/// M_hat the model's mass matrix at the previous tick's measured position (input "q"), computed as
/// tau(q, 0, e) - tau(q, 0, 0). The paper's step (eq. 8) is the gradient of eq. 7, whose loop gain per tick
/// is eta M^-1: it diverges where eta exceeds twice a joint's effective inertia (eta = 0.2 on a link of
/// 0.01 kg m^2). Weighted by M_hat it is a Newton step with loop gain eta M^-1 M_hat, about eta on every
/// joint, stable for 0 < eta < 2 while M_hat is within a factor 2 of M. eta is then dimensionless.
class OffsetAdapter final : public Block {
 public:
  /// The paper's step. `learning_rate` eta >= 0 [torque per unit acceleration], `smoothing` beta in
  /// (0, 1]; `reads_sample_trusted` adds the input "sample_trusted", `reads_learning_rate` the input
  /// "learning_rate" (see the class comment). Throws std::invalid_argument naming the parameter and its range.
  OffsetAdapter(int num_joints, double learning_rate, double smoothing, double period_sec,
                bool reads_sample_trusted = false, bool reads_learning_rate = false);
  /// The inertia-weighted step with `step_model`'s M_hat (not null; its joint count is the block's), eta
  /// >= 0 dimensionless; adds the input "q". Throws std::invalid_argument as above or for a null model.
  OffsetAdapter(std::shared_ptr<const InverseDynamicsModel> step_model, double learning_rate, double smoothing,
                double period_sec, bool reads_sample_trusted = false, bool reads_learning_rate = false);

  /// Scratch of the inertia-weighted step (none for the paper's step).
  std::unique_ptr<BlockWorkspace> MakeWorkspace() const override;

  /// Number of ticks whose measurement was rejected as non-finite.
  std::int64_t RejectedSamples(const Context& context) const;
  /// Number of ticks not learned from because "sample_trusted" was not > 0.5 (0 without that input).
  std::int64_t UntrustedSamples(const Context& context) const;
  /// The applied offset w in `context`.
  Eigen::VectorXd Offset(const Context& context) const;

  double learning_rate() const { return learning_rate_; }
  double smoothing() const { return smoothing_; }
  /// Whether the step is weighted by a model's mass matrix.
  bool inertia_weighted() const { return static_cast<bool>(step_model_); }
  /// Whether the block has the input "sample_trusted" and learns only on trusted ticks.
  bool reads_sample_trusted() const { return reads_sample_trusted_; }
  /// Whether the block has the input "learning_rate" and steps with it instead of learning_rate().
  bool reads_learning_rate() const { return reads_learning_rate_; }

 private:
  /// What a tick's update did with its measurement.
  enum class Outcome { kLearned, kRejected, kUntrusted };
  void DeclarePortsAndState(double period_sec);
  void CalcOffset(const BlockContext& context, VectorView out) const;
  void Update(const BlockContext& context, DiscreteValues& next) const;
  /// Writes this tick's raw (if not null) and applied offsets and says what became of the measurement
  /// (kLearned also when there is no previous tick to learn from).
  Outcome Advance(const BlockContext& context, double* raw, double* applied) const;

  int num_joints_;
  double learning_rate_;
  double smoothing_;
  std::shared_ptr<const InverseDynamicsModel> step_model_;  // null: the paper's step
  bool reads_sample_trusted_;
  bool reads_learning_rate_;
  InputPort qdd_desired_;
  InputPort qdd_actual_;
  InputPort q_;                    // inertia-weighted step only
  InputPort sample_trusted_;       // reads_sample_trusted only
  InputPort scheduled_rate_;       // reads_learning_rate only
  DiscreteStateIndex previous_q_;  // inertia-weighted step only
  DiscreteStateIndex raw_offset_;
  DiscreteStateIndex offset_;
  DiscreteStateIndex previous_qdd_desired_;
  DiscreteStateIndex has_previous_;       // 1 once a tick's desired acceleration is stored
  DiscreteStateIndex rejected_samples_;   // ticks whose non-finite acceleration was not learned from
  DiscreteStateIndex untrusted_samples_;  // ticks not learned from because "sample_trusted" was <= 0.5
};

}  // namespace idlearn
