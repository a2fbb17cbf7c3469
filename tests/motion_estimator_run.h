#pragma once
/// @file
/// Running a MotionEstimator on a table of positions, for the estimators' tests.

#include <Eigen/Core>
#include <functional>
#include <utility>
#include <vector>

#include "blocks/framework/block.h"
#include "blocks/framework/context.h"
#include "blocks/framework/diagram.h"
#include "blocks/framework/diagram_builder.h"
#include "blocks/framework/simulator.h"

namespace idlearn::testing {

/// Outputs "q" = column `tick` of a table (joints x ticks), reading no input.
class ScriptedPositions final : public Block {
 public:
  explicit ScriptedPositions(Eigen::MatrixXd columns) : columns_(std::move(columns)) {
    DeclareOutputPort(
        "q", static_cast<int>(columns_.rows()),
        [this](const BlockContext& c, VectorView out) { out = columns_.col(static_cast<Eigen::Index>(c.tick())); },
        DependsOn::Nothing());
  }

 private:
  Eigen::MatrixXd columns_;
};

/// An estimator's outputs at every tick.
struct EstimatorOutputs {
  std::vector<Eigen::VectorXd> qdot, qdd;
};

/// Feeds `samples` (joints x ticks) through an `Estimator`(joints, `estimator_args`...) and records its outputs
/// at every tick; `initial` (q0, qdot0, qdd0 per joint as columns) sets the initial motion if not empty, and
/// `at_end` (if set) sees the estimator and the context after the last tick.
template <class Estimator, class... Args>
EstimatorOutputs RunMotionEstimator(const Eigen::MatrixXd& samples, const Eigen::MatrixXd& initial,
                                    const std::function<void(const Estimator&, const Context&)>& at_end,
                                    Args&&... estimator_args) {
  DiagramBuilder builder;
  auto& source = builder.Add<ScriptedPositions>("source", samples);
  auto& estimator =
      builder.Add<Estimator>("estimator", static_cast<int>(samples.rows()), std::forward<Args>(estimator_args)...);
  builder.Connect(source.output("q"), estimator.input("q"));
  const Diagram diagram = builder.Build();
  Simulator simulator(diagram);
  if (initial.size() > 0) {
    estimator.SetInitialMotion(simulator.context(), initial.col(0), initial.col(1), initial.col(2));
  }
  EstimatorOutputs run;
  run.qdot.reserve(samples.cols());
  run.qdd.reserve(samples.cols());
  simulator.AddMonitor([&](const Context& c) {
    run.qdot.push_back(c.output(estimator.output("qdot")));
    run.qdd.push_back(c.output(estimator.output("qdd_actual")));
  });
  simulator.Initialize();
  for (Eigen::Index k = 1; k < samples.cols(); ++k) simulator.Step();
  if (at_end) at_end(estimator, simulator.context());
  return run;
}

}  // namespace idlearn::testing
