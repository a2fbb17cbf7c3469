#include "blocks/framework/logged_simulation.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "blocks/constant_source.h"
#include "blocks/framework/block.h"
#include "blocks/framework/diagram_builder.h"
#include "blocks/offset_adapter.h"
#include "tests/allocation_counter.h"
#include "tests/error_message_assertions.h"

namespace idlearn {
namespace {

constexpr double kDt = 0.01;

/// Constant desired and actual accelerations into an offset adapter (eta 0.5, no smoothing): w grows by
/// eta (desired - actual) per learning tick, w(k) = (0.5 k, -k).
Diagram ConstantErrorDiagram() {
  DiagramBuilder builder;
  auto& desired = builder.Add<ConstantSource>("desired", Eigen::Vector2d(1.0, -2.0));
  auto& actual = builder.Add<ConstantSource>("actual", Eigen::Vector2d(0.0, 0.0));
  auto& offset = builder.Add<OffsetAdapter>("offset", 2, 0.5, 1.0, kDt);
  builder.Connect(desired.output("value"), offset.input("qdd_desired"));
  builder.Connect(actual.output("value"), offset.input("qdd_actual"));
  return builder.Build();
}

/// A block whose output throws once the tick reaches `fail_at`.
class FailingSource final : public Block {
 public:
  explicit FailingSource(std::int64_t fail_at) {
    DeclareOutputPort(
        "value", 1,
        [fail_at](const BlockContext& c, VectorView out) {
          if (c.tick() >= fail_at) throw std::runtime_error("source gave up at tick " + std::to_string(c.tick()));
          out[0] = 1.0;
        },
        DependsOn::Nothing());
    DeclarePeriodicUpdate(kDt, [](const BlockContext&, DiscreteValues&) {});
  }
};

/// Outputs (0, 1) until tick `nan_at`, then (0, NaN).
class NanSource final : public Block {
 public:
  explicit NanSource(std::int64_t nan_at) {
    DeclareOutputPort(
        "value", 2,
        [nan_at](const BlockContext& c, VectorView out) {
          out << 0.0, c.tick() >= nan_at ? std::numeric_limits<double>::quiet_NaN() : 1.0;
        },
        DependsOn::Nothing());
    DeclarePeriodicUpdate(kDt, [](const BlockContext&, DiscreteValues&) {});
  }
};

TEST(LoggedSimulationTest, MonitorsSeeEveryTickAndTheStateAfterTheLastAndEachTickIsTimed) {
  const Diagram diagram = ConstantErrorDiagram();
  LoggedSimulation simulation(diagram, SimulatorOptions{}, 10);
  const OutputPort w = diagram.GetBlock("offset").output("w");
  std::vector<double> times, w0, w1;
  simulation.AddMonitor([&](const Context& c) {
    times.push_back(c.time_sec());
    w0.push_back(c.output(w)[0]);
    w1.push_back(c.output(w)[1]);
  });
  const SimulationOutcome outcome = simulation.Run();
  EXPECT_TRUE(outcome.finished());
  EXPECT_EQ(outcome.ticks_run, 10);
  ASSERT_EQ(times.size(), 11u);  // ticks 0..10
  EXPECT_EQ(simulation.simulator().context().tick(), 10);
  for (int k = 0; k <= 10; ++k) {
    EXPECT_NEAR(times[k], k * kDt, 1e-12) << k;
    // The output of tick k holds the steps learned from ticks 1..k (tick 0 has no previous desired value).
    EXPECT_NEAR(w0[k], 0.5 * 1.0 * k, 1e-12) << k;
    EXPECT_NEAR(w1[k], 0.5 * -2.0 * k, 1e-12) << k;
  }
  EXPECT_GT(outcome.tick_us.max, 0.0);
  EXPECT_LE(outcome.tick_us.median, outcome.tick_us.max);
}

TEST(LoggedSimulationTest, StreamsTheLoggedSignalsAsCsvRows) {
  const Diagram diagram = ConstantErrorDiagram();
  std::ostringstream csv;
  LoggedSimulation simulation(diagram, SimulatorOptions{}, 4, &csv);
  simulation.Log(diagram.GetBlock("offset").output("w"), "w");
  ASSERT_TRUE(simulation.Run().finished());
  EXPECT_EQ(csv.str(), "time_sec,w[0],w[1]\n0,0,0\n0.01,0.5,-1\n0.02,1,-2\n0.03,1.5,-3\n0.04,2,-4\n");
}

TEST(LoggedSimulationTest, AWatchedValueBeyondItsBoundStopsTheRunAtThatTick) {
  const Diagram diagram = ConstantErrorDiagram();
  std::ostringstream csv;
  LoggedSimulation simulation(diagram, SimulatorOptions{}, 100, &csv);
  const OutputPort w = diagram.GetBlock("offset").output("w");
  simulation.Log(w, "w");
  simulation.Watch(w, "w", 3.2);  // |w[1]| = k first exceeds 3.2 at tick 4
  int monitored = 0;
  simulation.AddMonitor([&](const Context&) { ++monitored; });
  const SimulationOutcome outcome = simulation.Run();
  ASSERT_TRUE(outcome.violation.has_value());
  EXPECT_FALSE(outcome.failure.has_value());
  EXPECT_FALSE(outcome.finished());
  EXPECT_EQ(outcome.ticks_run, 4);
  EXPECT_EQ(outcome.violation->tick, 4);
  EXPECT_NEAR(outcome.violation->time_sec, 0.04, 1e-12);
  EXPECT_EQ(outcome.violation->signal, "w");
  EXPECT_EQ(outcome.violation->component, 1);
  EXPECT_EQ(outcome.violation->value, -4.0);
  EXPECT_EQ(outcome.violation->bound, 3.2);
  EXPECT_EQ(outcome.violation->Describe(), "w[1] = -4 is beyond the bound |w| <= 3.2");
  EXPECT_EQ(monitored, 4);  // ticks 0..3; the offending evaluation is logged but not monitored
  const std::string text = csv.str();
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1 + 5);  // header, ticks 0..4
  EXPECT_EQ(simulation.simulator().context().tick(), 4);
}

TEST(LoggedSimulationTest, ANonFiniteWatchedValueStopsTheRun) {
  DiagramBuilder builder;
  builder.Add<NanSource>("nan", 2);
  const Diagram diagram = builder.Build();
  LoggedSimulation simulation(diagram, SimulatorOptions{}, 10);
  simulation.Watch(diagram.GetBlock("nan").output("value"), "x", 1e300);
  const SimulationOutcome outcome = simulation.Run();
  ASSERT_TRUE(outcome.violation.has_value());
  EXPECT_EQ(outcome.violation->tick, 2);
  EXPECT_EQ(outcome.ticks_run, 2);
  EXPECT_EQ(outcome.violation->component, 1);
  EXPECT_NE(outcome.violation->Describe().find("x[1] = nan is not finite"), std::string::npos)
      << outcome.violation->Describe();
}

TEST(LoggedSimulationTest, ATickThatThrowsEndsTheRunWithItsMessageAndTick) {
  DiagramBuilder builder;
  builder.Add<FailingSource>("source", 7);
  const Diagram diagram = builder.Build();
  LoggedSimulation simulation(diagram, SimulatorOptions{}, 20);
  const SimulationOutcome outcome = simulation.Run();
  ASSERT_TRUE(outcome.failure.has_value());
  EXPECT_FALSE(outcome.violation.has_value());
  EXPECT_EQ(*outcome.failure, "source gave up at tick 7");
  EXPECT_EQ(outcome.failure_tick, 7);
  EXPECT_NEAR(outcome.failure_time_sec, 0.07, 1e-12);
  EXPECT_EQ(outcome.ticks_run, 6);  // the step to tick 7 threw
}

TEST(LoggedSimulationTest, TicksAllocateNothingWhateverTheRunLength) {
  // Watching, streaming to a file and monitoring: the allocations of a run do not depend on its length.
  const Diagram diagram = ConstantErrorDiagram();
  const OutputPort w = diagram.GetBlock("offset").output("w");
  const std::string path = ::testing::TempDir() + "logged_simulation_test.csv";
  std::int64_t allocations[2] = {0, 0};
  const std::int64_t lengths[2] = {10, 2000};
  for (int i = 0; i < 2; ++i) {
    std::ofstream file(path);
    double sum = 0.0;
    LoggedSimulation simulation(diagram, SimulatorOptions{}, lengths[i], &file);
    simulation.Log(w, "w");
    simulation.Watch(w, "w", 1e9);
    simulation.AddMonitor([&sum, w](const Context& c) { sum += c.output(w)[0]; });
    idlearn::testing::ScopedAllocationCounter counter;
    ASSERT_TRUE(simulation.Run().finished());
    allocations[i] = counter.count();
  }
  EXPECT_EQ(allocations[0], allocations[1])
      << "a run of " << lengths[1] << " ticks allocated more than one of " << lengths[0];
  std::remove(path.c_str());
}

TEST(LoggedSimulationTest, RejectsARunWithoutTicksOrBeyondTheLimitAndABadWatch) {
  const Diagram diagram = ConstantErrorDiagram();
  EXPECT_THROWS_MESSAGE(LoggedSimulation(diagram, SimulatorOptions{}, 0), std::invalid_argument, "ticks", ">= 1");
  EXPECT_THROWS_MESSAGE(LoggedSimulation(diagram, SimulatorOptions{}, LoggedSimulation::kMaxTicks + 1),
                        std::invalid_argument, "ticks", "<= 100000000");
  LoggedSimulation simulation(diagram, SimulatorOptions{}, 3);
  EXPECT_THROWS_MESSAGE(simulation.Watch(diagram.GetBlock("offset").output("w"), "w", 0.0), std::invalid_argument,
                        "bound of 'w'", "> 0");
  EXPECT_THROW(simulation.Watch(OutputPort{}, "none", 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace idlearn
