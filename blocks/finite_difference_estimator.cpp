#include "blocks/finite_difference_estimator.h"

#include <stdexcept>
#include <string>

#include "blocks/framework/context.h"

namespace idlearn {

FiniteDifferenceEstimator::FiniteDifferenceEstimator(int num_joints, double period_sec)
    : num_joints_(num_joints), period_sec_(period_sec) {
  if (num_joints < 1) throw std::invalid_argument("FiniteDifferenceEstimator: num_joints must be >= 1");
  if (!(period_sec > 0.0)) throw std::invalid_argument("FiniteDifferenceEstimator: period_sec must be > 0");
  q_ = DeclareInputPort("q", num_joints);
  DeclareOutputPort("qdot", num_joints, &FiniteDifferenceEstimator::CalcVelocity);
  DeclareOutputPort("qdd_actual", num_joints, &FiniteDifferenceEstimator::CalcAcceleration);
  previous_ = DeclareDiscreteState("q_previous", Eigen::VectorXd::Zero(num_joints));
  before_previous_ = DeclareDiscreteState("q_before_previous", Eigen::VectorXd::Zero(num_joints));
  DeclarePeriodicUpdate(period_sec, &FiniteDifferenceEstimator::Update);
}

void FiniteDifferenceEstimator::SetInitialMotion(Context& context, const Eigen::VectorXd& q0,
                                                 const Eigen::VectorXd& qdot0, const Eigen::VectorXd& qdd0) const {
  const double dt = period_sec_;
  context.SetDiscreteState(*this, previous_, q0 - qdot0 * dt + 0.5 * qdd0 * dt * dt);
  context.SetDiscreteState(*this, before_previous_, q0 - 2.0 * qdot0 * dt + 2.0 * qdd0 * dt * dt);
}

void FiniteDifferenceEstimator::CalcVelocity(const BlockContext& context, VectorView out) const {
  out = (context.input(q_) - context.discrete_state(previous_)) / period_sec_;
}

void FiniteDifferenceEstimator::CalcAcceleration(const BlockContext& context, VectorView out) const {
  out = (context.input(q_) - 2.0 * context.discrete_state(previous_) + context.discrete_state(before_previous_)) /
        (period_sec_ * period_sec_);
}

void FiniteDifferenceEstimator::Update(const BlockContext& context, DiscreteValues& next) const {
  next.get(before_previous_) = context.discrete_state(previous_);
  next.get(previous_) = context.input(q_);
}

}  // namespace idlearn
