#include "blocks/measurement_gate.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "blocks/framework/context.h"
#include "solvers/message_number.h"

namespace idlearn {
MeasurementGate::MeasurementGate(int num_joints, const Params& params, double period_sec)
    : num_joints_(num_joints), params_(params), period_sec_(period_sec) {
  if (num_joints < 1) {
    throw std::invalid_argument("MeasurementGate: num_joints must be >= 1, got " + std::to_string(num_joints));
  }
  if (!(period_sec > 0.0) || !std::isfinite(period_sec)) {
    throw std::invalid_argument("MeasurementGate: period_sec must be finite and > 0, got " + MessageNumber(period_sec));
  }
  if (!(params.max_acceleration > 0.0) || !std::isfinite(params.max_acceleration)) {
    throw std::invalid_argument("MeasurementGate: max_acceleration must be finite and > 0 [units/s^2], got " +
                                MessageNumber(params.max_acceleration));
  }
  if (!(params.noise_allowance >= 0.0) || !std::isfinite(params.noise_allowance)) {
    throw std::invalid_argument("MeasurementGate: noise_allowance must be finite and >= 0 [units], got " +
                                MessageNumber(params.noise_allowance));
  }
  if (params.max_consecutive_replacements < 1 || params.max_consecutive_replacements > kMaxConsecutiveReplacements) {
    throw std::invalid_argument("MeasurementGate: max_consecutive_replacements must be in [1, " +
                                std::to_string(kMaxConsecutiveReplacements) + "], got " +
                                std::to_string(params.max_consecutive_replacements));
  }
  q_ = DeclareInputPort("q", num_joints);
  DeclareOutputPort("q", num_joints, &MeasurementGate::CalcPosition);
  DeclareOutputPort("fault", 1, &MeasurementGate::CalcFault);
  DeclareOutputPort("sample_trusted", 1, &MeasurementGate::CalcSampleTrusted);
  newest_ = DeclareDiscreteState("q_newest_accepted", Eigen::VectorXd::Zero(num_joints));
  older_ = DeclareDiscreteState("q_older_accepted", Eigen::VectorXd::Zero(num_joints));
  spacing_ = DeclareDiscreteState("accepted_spacing_ticks", Eigen::VectorXd::Ones(1));
  history_ = DeclareDiscreteState("accepted_history", Eigen::VectorXd::Zero(1));
  consecutive_ = DeclareDiscreteState("consecutive_replacements", Eigen::VectorXd::Zero(1));
  rejected_samples_ = DeclareDiscreteState("rejected_samples", Eigen::VectorXd::Zero(1));
  relocks_ = DeclareDiscreteState("relocks", Eigen::VectorXd::Zero(1));
  vouched_streak_ = DeclareDiscreteState("vouched_streak", Eigen::VectorXd::Zero(1));
  DeclarePeriodicUpdate(period_sec, &MeasurementGate::Update);
}

void MeasurementGate::SetInitialMotion(Context& context, const Eigen::VectorXd& q0, const Eigen::VectorXd& qdot0,
                                       const Eigen::VectorXd& qdd0) const {
  if (q0.size() != num_joints_ || qdot0.size() != num_joints_ || qdd0.size() != num_joints_) {
    throw std::invalid_argument("MeasurementGate::SetInitialMotion: q0, qdot0 and qdd0 must have " +
                                std::to_string(num_joints_) + " entries");
  }
  if (!q0.allFinite() || !qdot0.allFinite() || !qdd0.allFinite()) {
    throw std::invalid_argument("MeasurementGate::SetInitialMotion: q0, qdot0 and qdd0 must be finite");
  }
  const double dt = period_sec_;
  context.SetDiscreteState(*this, newest_, q0 - qdot0 * dt + 0.5 * qdd0 * dt * dt);
  context.SetDiscreteState(*this, older_, q0 - 2.0 * qdot0 * dt + 2.0 * qdd0 * dt * dt);
  context.SetDiscreteState(*this, spacing_, Eigen::VectorXd::Ones(1));
  context.SetDiscreteState(*this, history_, Eigen::VectorXd::Constant(1, 2.0));
  context.SetDiscreteState(*this, consecutive_, Eigen::VectorXd::Zero(1));
  context.SetDiscreteState(*this, vouched_streak_, Eigen::VectorXd::Constant(1, 2.0));
}

double MeasurementGate::Threshold(double j, double d) const {
  return 0.5 * params_.max_acceleration * period_sec_ * period_sec_ * j * (j + d) +
         2.0 * (1.0 + j / d) * params_.noise_allowance;
}

double MeasurementGate::Predict(const BlockContext& context, int i, double j) const {
  const double newest = context.discrete_state(newest_)[i];
  const double older = context.discrete_state(older_)[i];
  return newest + j / context.discrete_state(spacing_)[0] * (newest - older);
}

MeasurementGate::Verdict MeasurementGate::Judge(const BlockContext& context) const {
  const auto u = context.input(q_);
  const bool tested = context.discrete_state(history_)[0] >= 2.0;
  const double consecutive = context.discrete_state(consecutive_)[0];
  const bool locked = consecutive < static_cast<double>(params_.max_consecutive_replacements);
  const double j = consecutive + 1.0;
  const double threshold = Threshold(j, context.discrete_state(spacing_)[0]);
  bool finite = true;
  bool prediction_finite = true;
  bool outlier = false;
  for (int i = 0; i < num_joints_; ++i) {
    const double prediction = Predict(context, i, j);
    if (!std::isfinite(u[i])) finite = false;
    if (!std::isfinite(prediction)) prediction_finite = false;
    if (!(std::abs(u[i] - prediction) <= threshold)) outlier = true;
  }
  if (!finite) return tested && locked && prediction_finite ? Verdict::kExtrapolate : Verdict::kHold;
  if (!tested) return Verdict::kAccept;
  if (!locked) return Verdict::kRelock;
  if (!outlier) return Verdict::kAccept;
  return prediction_finite ? Verdict::kExtrapolate : Verdict::kHold;
}

void MeasurementGate::WriteOutput(const BlockContext& context, Verdict verdict, double* out) const {
  const auto u = context.input(q_);
  const bool tested = context.discrete_state(history_)[0] >= 2.0;
  // A hold repeats the last output: the extrapolation at j = M once the lock is lost, A before that.
  const double held_j =
      std::min(context.discrete_state(consecutive_)[0], static_cast<double>(params_.max_consecutive_replacements));
  const double j = context.discrete_state(consecutive_)[0] + 1.0;
  for (int i = 0; i < num_joints_; ++i) {
    switch (verdict) {
      case Verdict::kAccept:
      case Verdict::kRelock:
        out[i] = u[i];
        break;
      case Verdict::kExtrapolate:
        out[i] = Predict(context, i, j);
        break;
      case Verdict::kHold: {
        const double held = tested ? Predict(context, i, held_j) : context.discrete_state(newest_)[i];
        out[i] = std::isfinite(held) ? held : context.discrete_state(newest_)[i];
        break;
      }
    }
  }
}

void MeasurementGate::CalcPosition(const BlockContext& context, VectorView out) const {
  WriteOutput(context, Judge(context), out.data());
}

void MeasurementGate::CalcFault(const BlockContext& context, VectorView out) const {
  const Verdict verdict = Judge(context);
  out[0] = verdict == Verdict::kExtrapolate || verdict == Verdict::kHold ? 1.0 : 0.0;
}

bool MeasurementGate::Vouched(const BlockContext& context, Verdict verdict) const {
  return verdict == Verdict::kAccept && context.discrete_state(history_)[0] >= 2.0;
}

void MeasurementGate::CalcSampleTrusted(const BlockContext& context, VectorView out) const {
  const bool stencil_vouched = Vouched(context, Judge(context)) && context.discrete_state(vouched_streak_)[0] >= 2.0;
  out[0] = stencil_vouched ? 1.0 : 0.0;
}

void MeasurementGate::Update(const BlockContext& context, DiscreteValues& next) const {
  const Verdict verdict = Judge(context);
  const double history = context.discrete_state(history_)[0];
  const double consecutive = context.discrete_state(consecutive_)[0];
  next.get(vouched_streak_)[0] =
      Vouched(context, verdict) ? std::min(context.discrete_state(vouched_streak_)[0] + 1.0, 2.0) : 0.0;
  switch (verdict) {
    case Verdict::kAccept:
      next.get(older_) = context.discrete_state(newest_);
      next.get(newest_) = context.input(q_);
      next.get(spacing_)[0] = consecutive + 1.0;
      next.get(history_)[0] = std::min(history + 1.0, 2.0);
      next.get(consecutive_)[0] = 0.0;
      break;
    case Verdict::kRelock:
      next.get(newest_) = context.input(q_);
      next.get(history_)[0] = 1.0;
      next.get(consecutive_)[0] = 0.0;
      next.get(relocks_)[0] += 1.0;
      break;
    case Verdict::kExtrapolate:
    case Verdict::kHold:
      next.get(consecutive_)[0] = consecutive + 1.0;
      next.get(rejected_samples_)[0] += 1.0;
      break;
  }
}
std::int64_t MeasurementGate::RejectedSamples(const Context& context) const {
  return static_cast<std::int64_t>(context.discrete_state(*this, rejected_samples_)[0]);
}

std::int64_t MeasurementGate::Relocks(const Context& context) const {
  return static_cast<std::int64_t>(context.discrete_state(*this, relocks_)[0]);
}

}  // namespace idlearn
