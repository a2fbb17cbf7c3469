#include "blocks/offset_adapter.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "blocks/framework/context.h"

namespace idlearn {

OffsetAdapter::OffsetAdapter(int num_joints, double learning_rate, double smoothing, double period_sec)
    : num_joints_(num_joints), learning_rate_(learning_rate), smoothing_(smoothing) {
  if (num_joints < 1) throw std::invalid_argument("OffsetAdapter: num_joints must be >= 1");
  if (!(learning_rate >= 0.0) || !std::isfinite(learning_rate)) {
    throw std::invalid_argument("OffsetAdapter: learning_rate must be finite and >= 0, got " +
                                std::to_string(learning_rate));
  }
  if (!(smoothing > 0.0 && smoothing <= 1.0)) {
    throw std::invalid_argument("OffsetAdapter: smoothing must be in (0, 1], got " + std::to_string(smoothing));
  }
  qdd_desired_ = DeclareInputPort("qdd_desired", num_joints);
  qdd_actual_ = DeclareInputPort("qdd_actual", num_joints);
  DeclareOutputPort("w", num_joints, &OffsetAdapter::CalcOffset, DependsOn::Inputs({qdd_actual_}));
  raw_offset_ = DeclareDiscreteState("raw_offset", Eigen::VectorXd::Zero(num_joints));
  offset_ = DeclareDiscreteState("offset", Eigen::VectorXd::Zero(num_joints));
  previous_qdd_desired_ = DeclareDiscreteState("previous_qdd_desired", Eigen::VectorXd::Zero(num_joints));
  has_previous_ = DeclareDiscreteState("has_previous_tick", Eigen::VectorXd::Zero(1));
  rejected_samples_ = DeclareDiscreteState("rejected_samples", Eigen::VectorXd::Zero(1));
  DeclarePeriodicUpdate(period_sec, &OffsetAdapter::Update);
}

bool OffsetAdapter::Advance(const BlockContext& context, double* raw, double* applied) const {
  const auto raw_before = context.discrete_state(raw_offset_);
  const auto applied_before = context.discrete_state(offset_);
  const auto qdd_actual = context.input(qdd_actual_);
  const auto qdd_desired = context.discrete_state(previous_qdd_desired_);
  const bool learn = context.discrete_state(has_previous_)[0] != 0.0;  // a previous tick to learn from
  const bool finite = qdd_actual.allFinite() && qdd_desired.allFinite();
  for (int i = 0; i < num_joints_; ++i) {
    double r = raw_before[i];
    double w = applied_before[i];
    if (learn && finite) {
      r += learning_rate_ * (qdd_desired[i] - qdd_actual[i]);
      w = (1.0 - smoothing_) * w + smoothing_ * r;
    }
    if (raw != nullptr) raw[i] = r;
    applied[i] = w;
  }
  return !learn || finite;
}

void OffsetAdapter::CalcOffset(const BlockContext& context, VectorView out) const {
  Advance(context, nullptr, out.data());
}

void OffsetAdapter::Update(const BlockContext& context, DiscreteValues& next) const {
  if (!Advance(context, next.get(raw_offset_).data(), next.get(offset_).data())) next.get(rejected_samples_)[0] += 1.0;
  next.get(has_previous_)[0] = 1.0;
  next.get(previous_qdd_desired_) = context.input(qdd_desired_);
}

std::int64_t OffsetAdapter::RejectedSamples(const Context& context) const {
  return static_cast<std::int64_t>(context.discrete_state(*this, rejected_samples_)[0]);
}

Eigen::VectorXd OffsetAdapter::Offset(const Context& context) const { return context.discrete_state(*this, offset_); }

}  // namespace idlearn
