#include "blocks/learning_rate_schedule.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "blocks/framework/context.h"

namespace idlearn {
namespace {

void Require(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument("LearningRateSchedule: " + message);
}

bool FinitePositive(double x) { return std::isfinite(x) && x > 0.0; }

}  // namespace

void LearningRateSchedule::Validate(const Params& p) {
  Require(FinitePositive(p.min), "min must be finite and > 0, got " + std::to_string(p.min));
  Require(std::isfinite(p.max) && p.max >= p.min,
          "max must be finite and >= min (" + std::to_string(p.min) + "), got " + std::to_string(p.max));
  Require(FinitePositive(p.fall_time_sec),
          "fall_time_sec must be finite and > 0, got " + std::to_string(p.fall_time_sec));
  Require(FinitePositive(p.fast_time_sec),
          "fast_time_sec must be finite and > 0, got " + std::to_string(p.fast_time_sec));
  Require(std::isfinite(p.slow_time_sec) && p.slow_time_sec > p.fast_time_sec,
          "slow_time_sec must be finite and > fast_time_sec (" + std::to_string(p.fast_time_sec) + "), got " +
              std::to_string(p.slow_time_sec));
  Require(std::isfinite(p.rise_ratio) && p.rise_ratio >= 1.0,
          "rise_ratio must be finite and >= 1, got " + std::to_string(p.rise_ratio));
  Require(p.variance_threshold > 0.0 && p.variance_threshold <= 1.0,
          "variance_threshold must be in (0, 1], got " + std::to_string(p.variance_threshold));
  Require(p.initial == 0.0 || (p.initial >= p.min && p.initial <= p.max),
          "initial must be 0 (= max) or in [min, max] = [" + std::to_string(p.min) + ", " + std::to_string(p.max) +
              "], got " + std::to_string(p.initial));
}

LearningRateSchedule::LearningRateSchedule(int num_joints, const Params& params, double period_sec,
                                           bool reads_predictive_variance)
    : num_joints_(num_joints), params_(params), reads_predictive_variance_(reads_predictive_variance) {
  Require(num_joints >= 1, "num_joints must be >= 1, got " + std::to_string(num_joints));
  Require(FinitePositive(period_sec), "period_sec must be finite and > 0, got " + std::to_string(period_sec));
  Validate(params_);
  fast_gain_ = -std::expm1(-period_sec / params_.fast_time_sec);
  slow_gain_ = -std::expm1(-period_sec / params_.slow_time_sec);
  fall_factor_ = std::exp(-period_sec / params_.fall_time_sec);
  const int n = num_joints;
  qdd_desired_ = DeclareInputPort("qdd_desired", n);
  qdd_actual_ = DeclareInputPort("qdd_actual", n);
  if (reads_predictive_variance_) variance_ratio_ = DeclareInputPort("predictive_variance_ratio", n);
  DeclareOutputPort("learning_rate", n, &LearningRateSchedule::CalcLearningRate, DependsOn::Nothing());
  learning_rate_ = DeclareDiscreteState("learning_rate", Eigen::VectorXd::Constant(n, initial_rate()));
  fast_average_ = DeclareDiscreteState("fast_average", Eigen::VectorXd::Zero(n));
  slow_average_ = DeclareDiscreteState("slow_average", Eigen::VectorXd::Zero(n));
  has_average_ = DeclareDiscreteState("has_average", Eigen::VectorXd::Zero(n));
  variance_above_ = DeclareDiscreteState("variance_above_threshold", Eigen::VectorXd::Zero(n));
  previous_qdd_desired_ = DeclareDiscreteState("previous_qdd_desired", Eigen::VectorXd::Zero(n));
  has_previous_ = DeclareDiscreteState("has_previous_tick", Eigen::VectorXd::Zero(1));
  rejected_samples_ = DeclareDiscreteState("rejected_samples", Eigen::VectorXd::Zero(1));
  rises_ = DeclareDiscreteState("rises", Eigen::VectorXd::Zero(1));
  DeclarePeriodicUpdate(period_sec, &LearningRateSchedule::Update);
}

void LearningRateSchedule::CalcLearningRate(const BlockContext& context, VectorView out) const {
  out = context.discrete_state(learning_rate_);
}

void LearningRateSchedule::Update(const BlockContext& context, DiscreteValues& next) const {
  next.get(previous_qdd_desired_) = context.input(qdd_desired_);
  next.get(has_previous_)[0] = 1.0;
  if (context.discrete_state(has_previous_)[0] == 0.0) return;  // no previous tick to take e from
  const auto desired = context.discrete_state(previous_qdd_desired_);
  const auto actual = context.input(qdd_actual_);
  VectorView eta = next.get(learning_rate_);
  VectorView fast = next.get(fast_average_);
  VectorView slow = next.get(slow_average_);
  VectorView has_average = next.get(has_average_);
  VectorView above = next.get(variance_above_);
  bool rejected = false;
  double rises = 0.0;
  for (int j = 0; j < num_joints_; ++j) {
    const double e = desired[j] - actual[j];
    const double v = reads_predictive_variance_ ? context.input(variance_ratio_)[j] : 0.0;
    if (!std::isfinite(e) || !std::isfinite(v)) {
      rejected = true;
      continue;
    }
    const double e2 = std::min(e * e, std::numeric_limits<double>::max());
    if (has_average[j] == 0.0) {
      fast[j] = e2;
      slow[j] = e2;
      has_average[j] = 1.0;
    } else {
      fast[j] += fast_gain_ * (e2 - fast[j]);
      slow[j] += slow_gain_ * (e2 - slow[j]);
    }
    const bool variance_high = reads_predictive_variance_ && v > params_.variance_threshold;
    const bool variance_rose = variance_high && above[j] == 0.0;
    above[j] = variance_high ? 1.0 : 0.0;
    if (fast[j] > params_.rise_ratio * slow[j] || variance_rose) {
      if (eta[j] < params_.max) rises += 1.0;
      eta[j] = params_.max;
    } else if (fast[j] <= slow[j] && !variance_high) {
      eta[j] = std::max(params_.min, eta[j] * fall_factor_);
    }
  }
  if (rejected) next.get(rejected_samples_)[0] += 1.0;
  next.get(rises_)[0] += rises;
}

Eigen::VectorXd LearningRateSchedule::LearningRate(const Context& context) const {
  return context.discrete_state(*this, learning_rate_);
}

std::int64_t LearningRateSchedule::RejectedSamples(const Context& context) const {
  return static_cast<std::int64_t>(context.discrete_state(*this, rejected_samples_)[0]);
}

std::int64_t LearningRateSchedule::Rises(const Context& context) const {
  return static_cast<std::int64_t>(context.discrete_state(*this, rises_)[0]);
}

}  // namespace idlearn
