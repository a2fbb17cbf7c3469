#pragma once
/// @file
/// A falling learning rate for the offset adapter (the paper's future work): eta falls
/// while the residuals say the model is accurate and jumps back on a sudden change.

#include <Eigen/Core>
#include <cstdint>

#include "blocks/framework/block.h"

namespace idlearn {

/// One learning rate eta_j per joint in [Params::min, Params::max], from the acceleration error
/// e_j = qdd_d[k-1] - qdd_a[k-1] of the previous tick (inputs "qdd_desired" of this tick, stored, and
/// "qdd_actual", the previous tick's actual acceleration, as for OffsetAdapter) and, optionally, the GP's
/// predictive variance ratio v_j in [0, 1] at the query (input "predictive_variance_ratio", e.g.
/// GaussianProcessErrorModel's output of that name). At every update with e_j finite, per joint:
///   fast average   f_j <- f_j + a_f (e_j^2 - f_j),   a_f = 1 - exp(-dt / fast_time_sec)
///   slow average   s_j <- s_j + a_s (e_j^2 - s_j),   a_s = 1 - exp(-dt / slow_time_sec)
/// (both start at the first e_j^2; e_j^2 is capped at the largest double), then
///   sudden change  f_j > rise_ratio s_j, or v_j rose above variance_threshold this tick:  eta_j = max
///   accurate       f_j <= s_j and v_j <= variance_threshold:   eta_j <- max(min, eta_j exp(-dt / fall_time_sec))
///   otherwise      eta_j unchanged.
/// Without the variance input the v_j conditions are dropped. eta starts at Params::initial (max by default).
/// A joint whose e_j (or v_j)
/// is not finite is not updated (averages and eta kept); such ticks are counted in RejectedSamples().
///
/// Output "learning_rate" (one eta per joint) reads the state only (the rate of tick k follows the
/// residuals up to tick k-1's update), so it can feed OffsetAdapter's input "learning_rate" without a loop.
class LearningRateSchedule final : public Block {
 public:
  /// The rule's constants; ranges are checked by the constructor.
  struct Params {
    double min = 0.1;                 ///< lowest eta, > 0 (units of the adapter's eta)
    double max = 0.9;                 ///< highest eta (and the starting one by default), >= min, finite
    double fall_time_sec = 1.0;       ///< time constant of the geometric fall of eta [s], > 0
    double fast_time_sec = 0.05;      ///< time constant of the fast average of e^2 [s], > 0
    double slow_time_sec = 1.0;       ///< time constant of the slow average of e^2 [s], > fast_time_sec
    double rise_ratio = 4.0;          ///< fast / slow average above which eta jumps to max, >= 1
    double variance_threshold = 1.0;  ///< predictive variance ratio above which eta does not fall, (0, 1]
    double initial = 0.0;             ///< starting eta: 0 = max, else in [min, max]
  };

  /// `num_joints` >= 1, `period_sec` > 0 (the control tick); `reads_predictive_variance` adds the input
  /// "predictive_variance_ratio". Throws std::invalid_argument naming the parameter and its range.
  LearningRateSchedule(int num_joints, const Params& params, double period_sec, bool reads_predictive_variance = false);

  /// Throws std::invalid_argument naming the first parameter of `params` out of its range.
  static void Validate(const Params& params);

  /// The current eta per joint in `context`.
  Eigen::VectorXd LearningRate(const Context& context) const;
  /// Ticks with a non-finite input that were not learned from.
  std::int64_t RejectedSamples(const Context& context) const;
  /// Sudden changes that raised a joint's eta to max so far, summed over joints.
  std::int64_t Rises(const Context& context) const;

  /// The eta every joint starts at: Params::initial, or max if it is 0.
  double initial_rate() const { return params_.initial > 0.0 ? params_.initial : params_.max; }

  const Params& params() const { return params_; }
  bool reads_predictive_variance() const { return reads_predictive_variance_; }

 private:
  void CalcLearningRate(const BlockContext& context, VectorView out) const;
  void Update(const BlockContext& context, DiscreteValues& next) const;

  int num_joints_;
  Params params_;
  bool reads_predictive_variance_;
  double fast_gain_;    // a_f
  double slow_gain_;    // a_s
  double fall_factor_;  // exp(-dt / fall_time_sec)
  InputPort qdd_desired_;
  InputPort qdd_actual_;
  InputPort variance_ratio_;  // reads_predictive_variance only
  DiscreteStateIndex learning_rate_;
  DiscreteStateIndex fast_average_;
  DiscreteStateIndex slow_average_;
  DiscreteStateIndex has_average_;     // per joint: 1 once an e^2 has been averaged
  DiscreteStateIndex variance_above_;  // per joint: 1 if the last finite v was above the threshold
  DiscreteStateIndex previous_qdd_desired_;
  DiscreteStateIndex has_previous_;  // 1 once a tick's desired acceleration is stored
  DiscreteStateIndex rejected_samples_;
  DiscreteStateIndex rises_;
};

}  // namespace idlearn
