#pragma once
/// @file
/// A test plant shared by the policy tests: the exact discretisation of a double integrator.

#include <Eigen/Core>

#include "blocks/framework/block.h"
#include "blocks/framework/context.h"

namespace idlearn::testing {

/// Exact discretisation of q'' = qdd over one period (qdd held): the plant of the closed-loop policy
/// tests. Input "qdd"; outputs "q" and "qdot" read the state only; q starts at q0, qdot at 0.
class DiscreteDoubleIntegrator final : public Block {
 public:
  DiscreteDoubleIntegrator(const Eigen::VectorXd& q0, double period_sec) : period_sec_(period_sec) {
    const int n = static_cast<int>(q0.size());
    qdd_ = DeclareInputPort("qdd", n);
    q_ = DeclareDiscreteState("q", q0);
    qdot_ = DeclareDiscreteState("qdot", Eigen::VectorXd::Zero(n));
    DeclareOutputPort(
        "q", n, [this](const BlockContext& c, VectorView out) { out = c.discrete_state(q_); }, DependsOn::Nothing());
    DeclareOutputPort(
        "qdot", n, [this](const BlockContext& c, VectorView out) { out = c.discrete_state(qdot_); },
        DependsOn::Nothing());
    DeclarePeriodicUpdate(period_sec, [this](const BlockContext& c, DiscreteValues& next) {
      const auto a = c.input(qdd_);
      const auto v = c.discrete_state(qdot_);
      next.get(q_) = c.discrete_state(q_) + period_sec_ * v + 0.5 * period_sec_ * period_sec_ * a;
      next.get(qdot_) = v + period_sec_ * a;
    });
  }

 private:
  double period_sec_;
  InputPort qdd_;
  DiscreteStateIndex q_, qdot_;
};

}  // namespace idlearn::testing
