#pragma once
/// @file
/// The adaptive torque offset w of the CONST controller (the paper's eq. 8).

#include <Eigen/Core>

#include "blocks/framework/block.h"

namespace idlearn {

/// Online gradient descent on the acceleration error (eq. 7-8) with exponential smoothing:
///   raw offset       r[k] = r[k-1] + eta * (qdd_d[k-1] - qdd_a[k-1])
///   applied offset   w[k] = (1 - beta) * w[k-1] + beta * r[k]          (beta = smoothing, 1 = none)
/// where qdd_a[k-1] is the actual acceleration of the previous tick (input "qdd_actual", from the
/// finite-difference estimator) and qdd_d[k-1] the desired acceleration of that tick (held in the state).
/// Output "w" [N or N m] feeds through from "qdd_actual" only. A tick whose accelerations are not finite
/// leaves r and w unchanged and is counted in RejectedSamples().
class OffsetAdapter final : public Block {
 public:
  /// `learning_rate` eta >= 0 [torque per unit acceleration], `smoothing` beta in (0, 1].
  /// Throws std::invalid_argument naming the parameter and its range.
  OffsetAdapter(int num_joints, double learning_rate, double smoothing, double period_sec);

  /// Number of ticks whose measurement was rejected as non-finite.
  std::int64_t RejectedSamples(const Context& context) const;
  /// The applied offset w in `context`.
  Eigen::VectorXd Offset(const Context& context) const;

  double learning_rate() const { return learning_rate_; }
  double smoothing() const { return smoothing_; }

 private:
  void CalcOffset(const BlockContext& context, VectorView out) const;
  void Update(const BlockContext& context, DiscreteValues& next) const;
  /// Writes this tick's raw (if not null) and applied offsets; returns false if the measurement is rejected.
  bool Advance(const BlockContext& context, double* raw, double* applied) const;

  int num_joints_;
  double learning_rate_;
  double smoothing_;
  InputPort qdd_desired_;
  InputPort qdd_actual_;
  DiscreteStateIndex raw_offset_;
  DiscreteStateIndex offset_;
  DiscreteStateIndex previous_qdd_desired_;
  DiscreteStateIndex has_previous_;      // 1 once a tick's desired acceleration is stored
  DiscreteStateIndex rejected_samples_;  // ticks whose non-finite acceleration was not learned from
};

}  // namespace idlearn
