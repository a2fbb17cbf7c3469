#include "blocks/framework/logged_simulation.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <stdexcept>

#include "blocks/constant_source.h"
#include "blocks/framework/diagram_builder.h"
#include "blocks/offset_adapter.h"
#include "tests/error_message_assertions.h"

namespace idlearn {
namespace {

constexpr double kDt = 0.01;

/// Constant desired and actual accelerations into an offset adapter (eta 0.5, no smoothing): w grows by
/// eta (desired - actual) per learning tick.
Diagram ConstantErrorDiagram() {
  DiagramBuilder builder;
  auto& desired = builder.Add<ConstantSource>("desired", Eigen::Vector2d(1.0, -2.0));
  auto& actual = builder.Add<ConstantSource>("actual", Eigen::Vector2d(0.0, 0.0));
  auto& offset = builder.Add<OffsetAdapter>("offset", 2, 0.5, 1.0, kDt);
  builder.Connect(desired.output("value"), offset.input("qdd_desired"));
  builder.Connect(actual.output("value"), offset.input("qdd_actual"));
  return builder.Build();
}

TEST(LoggedSimulationTest, LogsEveryTickAndTheStateAfterTheLastAndTimesEachTick) {
  const Diagram diagram = ConstantErrorDiagram();
  LoggedSimulation simulation(diagram, SimulatorOptions{}, 10);
  simulation.Log(diagram.GetBlock("offset").output("w"), "w");
  const SampleSummary tick = simulation.Run();
  const SignalLogger& log = simulation.log();
  ASSERT_EQ(log.rows(), 11);  // ticks 0..10
  EXPECT_EQ(simulation.simulator().context().tick(), 10);
  const auto time = log.data().col(0);
  const auto w = log.Signal("w");
  for (int k = 0; k <= 10; ++k) {
    EXPECT_NEAR(time[k], k * kDt, 1e-12) << k;
    // The output of tick k holds the steps learned from ticks 1..k (tick 0 has no previous desired value).
    EXPECT_NEAR(w(k, 0), 0.5 * 1.0 * k, 1e-12) << k;
    EXPECT_NEAR(w(k, 1), 0.5 * -2.0 * k, 1e-12) << k;
  }
  EXPECT_GT(tick.max, 0.0);
  EXPECT_LE(tick.median, tick.max);
}

TEST(LoggedSimulationTest, RejectsARunWithoutTicks) {
  const Diagram diagram = ConstantErrorDiagram();
  EXPECT_THROWS_MESSAGE(LoggedSimulation(diagram, SimulatorOptions{}, 0), std::invalid_argument, "ticks", ">= 1");
}

}  // namespace
}  // namespace idlearn
