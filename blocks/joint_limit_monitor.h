#pragma once
/// @file
/// Counts the ticks at which measured joint positions leave their limits.

#include <Eigen/Core>
#include <cstdint>

#include "blocks/framework/block.h"

namespace idlearn {

class Context;

/// Input "q" (n) [rad]. Every update (period_sec) counts, in named discrete-state groups, the ticks at which
/// any joint is outside [lower, upper] ("violation_ticks", 1 value) and, per joint, the ticks at which that
/// joint is ("joint_violations", n values). A position on a limit is inside; a non-finite position is counted
/// as a violation (it cannot be shown to be inside). Output "violations" (1) = violation_ticks so far, i.e.
/// over the ticks before the current one (reads state only, so the monitor never forms an algebraic loop).
class JointLimitMonitor final : public Block {
 public:
  /// `lower`, `upper`: n >= 1 finite limits [rad] each, lower < upper per joint; `period_sec` > 0.
  /// Throws std::invalid_argument naming the argument (and joint) and the allowed range.
  JointLimitMonitor(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper, double period_sec);

  int num_joints() const { return static_cast<int>(lower_.size()); }
  /// Ticks so far at which at least one joint was outside its limits.
  std::int64_t ViolationTicks(const Context& context) const;
  /// Per joint, the ticks so far at which that joint was outside its limits.
  Eigen::VectorXd JointViolations(const Context& context) const;

 private:
  void CalcViolations(const BlockContext& context, VectorView out) const;
  void Update(const BlockContext& context, DiscreteValues& next) const;

  Eigen::VectorXd lower_;
  Eigen::VectorXd upper_;
  InputPort q_;
  DiscreteStateIndex violation_ticks_;
  DiscreteStateIndex joint_violations_;
};

}  // namespace idlearn
