#include "blocks/sinusoidal_trajectory.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace idlearn {
namespace {
constexpr double kTwoPi = 6.283185307179586476925286766559;
}

SinusoidalTrajectory SinusoidalTrajectory::PlanarFigureEight() {
  return SinusoidalTrajectory(Eigen::VectorXd::Zero(2), {{0, 0.4, 0.2, 0.0}, {1, 0.2, 0.4, 0.0}});
}

SinusoidalTrajectory::SinusoidalTrajectory(const Eigen::VectorXd& offsets, std::vector<Term> terms)
    : offsets_(offsets), terms_(std::move(terms)) {
  if (offsets_.size() < 1 || !offsets_.allFinite()) {
    throw std::invalid_argument("SinusoidalTrajectory: offsets must have >= 1 finite entries");
  }
  for (const Term& term : terms_) {
    if (term.joint < 0 || term.joint >= offsets_.size() || !std::isfinite(term.amplitude) ||
        !std::isfinite(term.frequency_hz) || !std::isfinite(term.phase_rad)) {
      throw std::invalid_argument("SinusoidalTrajectory: a term has joint " + std::to_string(term.joint) +
                                  " outside [0, " + std::to_string(offsets_.size()) + ") or a non-finite value");
    }
  }
  const int n = num_joints();
  DeclareOutputPort("q_ref", n, &SinusoidalTrajectory::CalcPosition, DependsOn::Nothing());
  DeclareOutputPort("qdot_ref", n, &SinusoidalTrajectory::CalcVelocity, DependsOn::Nothing());
  DeclareOutputPort("qdd_ref", n, &SinusoidalTrajectory::CalcAcceleration, DependsOn::Nothing());
}

void SinusoidalTrajectory::EvaluateDerivative(double t, int order, double* out) const {
  for (int i = 0; i < num_joints(); ++i) out[i] = order == 0 ? offsets_[i] : 0.0;
  for (const Term& term : terms_) {
    const double w = kTwoPi * term.frequency_hz;
    const double phase = w * t + term.phase_rad;
    const double value = order == 0   ? term.amplitude * std::sin(phase)
                         : order == 1 ? term.amplitude * w * std::cos(phase)
                                      : -term.amplitude * w * w * std::sin(phase);
    out[term.joint] += value;
  }
}

void SinusoidalTrajectory::Evaluate(double t_sec, Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> qdot,
                                    Eigen::Ref<Eigen::VectorXd> qdd) const {
  EvaluateDerivative(t_sec, 0, q.data());
  EvaluateDerivative(t_sec, 1, qdot.data());
  EvaluateDerivative(t_sec, 2, qdd.data());
}

void SinusoidalTrajectory::CalcPosition(const BlockContext& context, VectorView out) const {
  EvaluateDerivative(context.time_sec(), 0, out.data());
}
void SinusoidalTrajectory::CalcVelocity(const BlockContext& context, VectorView out) const {
  EvaluateDerivative(context.time_sec(), 1, out.data());
}
void SinusoidalTrajectory::CalcAcceleration(const BlockContext& context, VectorView out) const {
  EvaluateDerivative(context.time_sec(), 2, out.data());
}

}  // namespace idlearn
