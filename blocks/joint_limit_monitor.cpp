#include "blocks/joint_limit_monitor.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "blocks/framework/context.h"
#include "solvers/message_number.h"

namespace idlearn {
JointLimitMonitor::JointLimitMonitor(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper, double period_sec)
    : lower_(lower), upper_(upper) {
  const std::string prefix = "JointLimitMonitor: ";
  if (lower.size() < 1) throw std::invalid_argument(prefix + "lower must have >= 1 joint, got 0");
  if (upper.size() != lower.size()) {
    throw std::invalid_argument(prefix + "upper must have as many values as lower (" + std::to_string(lower.size()) +
                                "), got " + std::to_string(upper.size()));
  }
  for (Eigen::Index j = 0; j < lower.size(); ++j) {
    const std::string joint = "[" + std::to_string(j) + "]";
    if (!std::isfinite(lower[j]) || !std::isfinite(upper[j])) {
      throw std::invalid_argument(prefix + "lower" + joint + " and upper" + joint + " must be finite");
    }
    if (!(lower[j] < upper[j])) {
      throw std::invalid_argument(prefix + "lower" + joint + " must be < upper" + joint + ", got " +
                                  MessageNumber(lower[j]) + " >= " + MessageNumber(upper[j]));
    }
  }
  if (!std::isfinite(period_sec) || !(period_sec > 0.0)) {
    throw std::invalid_argument(prefix + "period_sec must be finite and > 0, got " + MessageNumber(period_sec));
  }
  q_ = DeclareInputPort("q", static_cast<int>(lower.size()));
  DeclareOutputPort("violations", 1, &JointLimitMonitor::CalcViolations, DependsOn::Nothing());
  violation_ticks_ = DeclareDiscreteState("violation_ticks", Eigen::VectorXd::Zero(1));
  joint_violations_ = DeclareDiscreteState("joint_violations", Eigen::VectorXd::Zero(lower.size()));
  DeclarePeriodicUpdate(period_sec, &JointLimitMonitor::Update);
}

void JointLimitMonitor::CalcViolations(const BlockContext& context, VectorView out) const {
  out[0] = context.discrete_state(violation_ticks_)[0];
}

void JointLimitMonitor::Update(const BlockContext& context, DiscreteValues& next) const {
  const auto q = context.input(q_);
  auto joint_violations = next.get(joint_violations_);
  bool any = false;
  for (Eigen::Index j = 0; j < q.size(); ++j) {
    const bool inside = q[j] >= lower_[j] && q[j] <= upper_[j];  // false for NaN
    if (!inside) {
      joint_violations[j] += 1.0;
      any = true;
    }
  }
  if (any) next.get(violation_ticks_)[0] += 1.0;
}

std::int64_t JointLimitMonitor::ViolationTicks(const Context& context) const {
  return static_cast<std::int64_t>(context.discrete_state(*this, violation_ticks_)[0]);
}

Eigen::VectorXd JointLimitMonitor::JointViolations(const Context& context) const {
  return context.discrete_state(*this, joint_violations_);
}

}  // namespace idlearn
