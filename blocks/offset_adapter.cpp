#include "blocks/offset_adapter.h"

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "blocks/framework/context.h"

namespace idlearn {
namespace {

/// Scratch of the inertia-weighted step: M_hat e = tau(q, 0, e) - tau(q, 0, 0), and the (q, e) it was last
/// computed for: the output and the update of a tick evaluate the same step, so the second reuses it.
struct WeightedStepWorkspace final : BlockWorkspace {
  explicit WeightedStepWorkspace(int n)
      : zero(Eigen::VectorXd::Zero(n)),
        error(n),
        torque_with_error(n),
        torque_at_rest(n),
        step(n),
        step_q(n),
        step_error(n) {}
  Eigen::VectorXd zero, error, torque_with_error, torque_at_rest, step;
  Eigen::VectorXd step_q, step_error;  ///< the arguments of `step`
  bool has_step = false;
  std::unique_ptr<BlockWorkspace> model;
};

}  // namespace

OffsetAdapter::OffsetAdapter(std::shared_ptr<const InverseDynamicsModel> step_model, double learning_rate,
                             double smoothing, double period_sec, bool reads_sample_trusted, bool reads_learning_rate)
    : num_joints_(step_model ? step_model->num_joints() : 0),
      learning_rate_(learning_rate),
      smoothing_(smoothing),
      step_model_(std::move(step_model)),
      reads_sample_trusted_(reads_sample_trusted),
      reads_learning_rate_(reads_learning_rate) {
  if (!step_model_) throw std::invalid_argument("OffsetAdapter: the step model must not be null");
  DeclarePortsAndState(period_sec);
}

OffsetAdapter::OffsetAdapter(int num_joints, double learning_rate, double smoothing, double period_sec,
                             bool reads_sample_trusted, bool reads_learning_rate)
    : num_joints_(num_joints),
      learning_rate_(learning_rate),
      smoothing_(smoothing),
      reads_sample_trusted_(reads_sample_trusted),
      reads_learning_rate_(reads_learning_rate) {
  DeclarePortsAndState(period_sec);
}

void OffsetAdapter::DeclarePortsAndState(double period_sec) {
  const int num_joints = num_joints_;
  if (num_joints < 1) throw std::invalid_argument("OffsetAdapter: num_joints must be >= 1");
  if (!(learning_rate_ >= 0.0) || !std::isfinite(learning_rate_)) {
    throw std::invalid_argument("OffsetAdapter: learning_rate must be finite and >= 0, got " +
                                std::to_string(learning_rate_));
  }
  if (!(smoothing_ > 0.0 && smoothing_ <= 1.0)) {
    throw std::invalid_argument("OffsetAdapter: smoothing must be in (0, 1], got " + std::to_string(smoothing_));
  }
  qdd_desired_ = DeclareInputPort("qdd_desired", num_joints);
  qdd_actual_ = DeclareInputPort("qdd_actual", num_joints);
  if (reads_sample_trusted_) sample_trusted_ = DeclareInputPort("sample_trusted", 1);
  if (reads_learning_rate_) scheduled_rate_ = DeclareInputPort("learning_rate", num_joints);
  std::vector<InputPort> w_reads = {qdd_actual_};
  if (reads_sample_trusted_) w_reads.push_back(sample_trusted_);
  if (reads_learning_rate_) w_reads.push_back(scheduled_rate_);
  DeclareOutputPort("w", num_joints, &OffsetAdapter::CalcOffset, DependsOn::Inputs(w_reads));
  raw_offset_ = DeclareDiscreteState("raw_offset", Eigen::VectorXd::Zero(num_joints));
  offset_ = DeclareDiscreteState("offset", Eigen::VectorXd::Zero(num_joints));
  previous_qdd_desired_ = DeclareDiscreteState("previous_qdd_desired", Eigen::VectorXd::Zero(num_joints));
  has_previous_ = DeclareDiscreteState("has_previous_tick", Eigen::VectorXd::Zero(1));
  rejected_samples_ = DeclareDiscreteState("rejected_samples", Eigen::VectorXd::Zero(1));
  untrusted_samples_ = DeclareDiscreteState("untrusted_samples", Eigen::VectorXd::Zero(1));
  if (step_model_) {
    q_ = DeclareInputPort("q", num_joints);
    previous_q_ = DeclareDiscreteState("previous_q", Eigen::VectorXd::Zero(num_joints));
  }
  DeclarePeriodicUpdate(period_sec, &OffsetAdapter::Update);
}

std::unique_ptr<BlockWorkspace> OffsetAdapter::MakeWorkspace() const {
  if (!step_model_) return nullptr;
  auto workspace = std::make_unique<WeightedStepWorkspace>(num_joints_);
  workspace->model = step_model_->MakeWorkspace();
  return workspace;
}

OffsetAdapter::Outcome OffsetAdapter::Advance(const BlockContext& context, double* raw, double* applied) const {
  const auto raw_before = context.discrete_state(raw_offset_);
  const auto applied_before = context.discrete_state(offset_);
  const auto qdd_actual = context.input(qdd_actual_);
  const auto qdd_desired = context.discrete_state(previous_qdd_desired_);
  const bool has_previous = context.discrete_state(has_previous_)[0] != 0.0;  // a previous tick to learn from
  const bool untrusted = has_previous && reads_sample_trusted_ && !(context.input(sample_trusted_)[0] > 0.5);
  const bool learn = has_previous && !untrusted;
  bool finite = !learn || (qdd_actual.allFinite() && qdd_desired.allFinite());
  const double* scheduled = nullptr;  // the scheduled eta per joint, if any
  if (reads_learning_rate_ && learn) {
    const auto rate = context.input(scheduled_rate_);
    finite = finite && rate.allFinite() && (rate.array() >= 0.0).all();
    scheduled = rate.data();
  }
  const double* step = nullptr;  // the weighted step M_hat e, if any
  if (step_model_ && learn && finite) {
    auto& ws = context.workspace<WeightedStepWorkspace>();
    const auto q = context.discrete_state(previous_q_);
    ws.error = qdd_desired - qdd_actual;
    if (!(ws.has_step && ws.step_q == q && ws.step_error == ws.error)) {
      step_model_->CalcTorque(q, ws.zero, ws.error, ws.torque_with_error, ws.model.get());
      step_model_->CalcTorque(q, ws.zero, ws.zero, ws.torque_at_rest, ws.model.get());
      ws.step = ws.torque_with_error - ws.torque_at_rest;
      ws.step_q = q;
      ws.step_error = ws.error;
      ws.has_step = true;
    }
    finite = q.allFinite() && ws.step.allFinite();
    step = ws.step.data();
  }
  for (int i = 0; i < num_joints_; ++i) {
    double r = raw_before[i];
    double w = applied_before[i];
    if (learn && finite) {
      const double eta = scheduled != nullptr ? scheduled[i] : learning_rate_;
      r += eta * (step != nullptr ? step[i] : qdd_desired[i] - qdd_actual[i]);
      w = (1.0 - smoothing_) * w + smoothing_ * r;
    }
    if (raw != nullptr) raw[i] = r;
    applied[i] = w;
  }
  if (untrusted) return Outcome::kUntrusted;
  return finite ? Outcome::kLearned : Outcome::kRejected;
}

void OffsetAdapter::CalcOffset(const BlockContext& context, VectorView out) const {
  Advance(context, nullptr, out.data());
}

void OffsetAdapter::Update(const BlockContext& context, DiscreteValues& next) const {
  const Outcome outcome = Advance(context, next.get(raw_offset_).data(), next.get(offset_).data());
  if (outcome == Outcome::kRejected) next.get(rejected_samples_)[0] += 1.0;
  if (outcome == Outcome::kUntrusted) next.get(untrusted_samples_)[0] += 1.0;
  next.get(has_previous_)[0] = 1.0;
  next.get(previous_qdd_desired_) = context.input(qdd_desired_);
  if (step_model_) next.get(previous_q_) = context.input(q_);
}

std::int64_t OffsetAdapter::RejectedSamples(const Context& context) const {
  return static_cast<std::int64_t>(context.discrete_state(*this, rejected_samples_)[0]);
}

std::int64_t OffsetAdapter::UntrustedSamples(const Context& context) const {
  return static_cast<std::int64_t>(context.discrete_state(*this, untrusted_samples_)[0]);
}

Eigen::VectorXd OffsetAdapter::Offset(const Context& context) const { return context.discrete_state(*this, offset_); }

}  // namespace idlearn
