// Simulator::TimedStep(): the same tick as Step(), with the durations of its phases.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cstdint>
#include <stdexcept>

#include "blocks/constant_source.h"
#include "blocks/framework/context.h"
#include "blocks/framework/diagram.h"
#include "blocks/framework/diagram_builder.h"
#include "blocks/framework/simulator.h"
#include "diagrams/planar/planar_config.h"
#include "diagrams/planar/planar_scenario.h"
#include "tests/allocation_counter.h"

namespace idlearn {
namespace {

PlanarConfig GpConstConfig() {
  PlanarConfig config;
  config.variant = ControllerVariant::kGpConst;
  config.noise_std = 1e-4;
  return config;
}

TEST(SimulatorTimedStepTest, SameTicksAsStepWithPhaseDurations) {
  const PlanarScenario scenario(GpConstConfig());
  SimulatorOptions options;
  options.integrator = GpConstConfig().integrator;
  Simulator stepped(scenario.diagram(), options), timed(scenario.diagram(), options);
  for (Simulator* simulator : {&stepped, &timed}) {
    scenario.SetInitialConditions(simulator->context());
    simulator->Initialize();
  }
  const OutputPort psi = scenario.diagram().GetBlock("gp").output("psi");
  for (int k = 0; k < 80; ++k) {
    stepped.Step();
    const StepPhaseDurations durations = timed.TimedStep();
    EXPECT_GE(durations.discrete_update_us, 0.0);
    EXPECT_GE(durations.integration_us, 0.0);
    EXPECT_GE(durations.output_evaluation_us, 0.0);
    EXPECT_EQ(durations.controller_us(), durations.discrete_update_us + durations.output_evaluation_us);
  }
  EXPECT_EQ(timed.context().tick(), 80);
  EXPECT_EQ(timed.context().time_sec(), stepped.context().time_sec());
  // Bit-identical: the timing changes nothing in the tick.
  EXPECT_EQ(timed.context().continuous_state(scenario.plant()), stepped.context().continuous_state(scenario.plant()));
  EXPECT_EQ(timed.context().output(psi), stepped.context().output(psi));
  EXPECT_TRUE(timed.context().output(psi).allFinite());
  EXPECT_NE(timed.context().output(psi).norm(), 0.0);
}

TEST(SimulatorTimedStepTest, NoIntegrationTimeWithoutContinuousState) {
  DiagramBuilder builder;
  builder.Add<ConstantSource>("constant", Eigen::VectorXd::Ones(2));
  const Diagram diagram = builder.Build();
  SimulatorOptions options;
  options.tick_period_sec = 0.001;
  Simulator simulator(diagram, options);
  simulator.Initialize();
  const StepPhaseDurations durations = simulator.TimedStep();
  EXPECT_EQ(durations.integration_us, 0.0);
  EXPECT_EQ(simulator.context().tick(), 1);
}

TEST(SimulatorTimedStepTest, TimedStepBeforeInitializeIsRefused) {
  const PlanarScenario scenario(GpConstConfig());
  Simulator simulator(scenario.diagram());
  EXPECT_THROW(simulator.TimedStep(), std::logic_error);
}

TEST(SimulatorTimedStepTest, TimedStepDoesNotAllocate) {
  const PlanarScenario scenario(GpConstConfig());
  SimulatorOptions options;
  options.integrator = GpConstConfig().integrator;
  Simulator simulator(scenario.diagram(), options);
  scenario.SetInitialConditions(simulator.context());
  simulator.Initialize();
  for (int k = 0; k < 60; ++k) simulator.Step();  // the 50-point window filled
  std::int64_t allocations = 0;
  {
    idlearn::testing::ScopedAllocationCounter counter;
    for (int k = 0; k < 100; ++k) simulator.TimedStep();
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
}

}  // namespace
}  // namespace idlearn
