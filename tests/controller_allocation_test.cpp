// The real-time property of the control loop: after Initialize(), a tick performs no heap allocation.

#include <gtest/gtest.h>

#include <cstdint>
#include <iostream>

#include "blocks/framework/context.h"
#include "blocks/framework/diagram.h"
#include "blocks/framework/simulator.h"
#include "diagrams/kuka/kuka_config.h"
#include "diagrams/kuka/kuka_scenario.h"
#include "diagrams/planar/planar_config.h"
#include "diagrams/planar/planar_scenario.h"
#include "tests/allocation_counter.h"

namespace idlearn {
namespace {

constexpr int kWarmUpTicks = 60;  // > the 50-point window: the GP predicts and refits every tick
constexpr int kMeasuredTicks = 100;

PlanarConfig GpConstConfig() {
  PlanarConfig config;  // the planar study's defaults
  config.variant = ControllerVariant::kGpConst;
  config.noise_std = 1e-4;
  return config;
}

std::int64_t HyperparameterUpdates(const GaussianProcessErrorModel& gp, const Context& context) {
  return gp.AcceptedUpdates(context) + gp.RejectedUpdates(context);
}

TEST(ControllerAllocationTest, ControllerBlocksDoNotAllocatePerTick) {
  const PlanarScenario scenario(GpConstConfig());
  const Diagram& diagram = scenario.diagram();
  const GaussianProcessErrorModel* gp = scenario.error_model();
  ASSERT_NE(gp, nullptr);
  SimulatorOptions options;
  options.integrator = GpConstConfig().integrator;
  Simulator simulator(diagram, options);
  scenario.SetInitialConditions(simulator.context());
  simulator.Initialize();
  for (int k = 0; k < kWarmUpTicks; ++k) simulator.Step();
  Context& context = simulator.context();
  ASSERT_EQ(gp->WindowCount(context), 50);
  const std::int64_t updates_before = HyperparameterUpdates(*gp, context);

  const double dt = diagram.tick_period_sec();
  std::int64_t allocations = 0;
  {
    idlearn::testing::ScopedAllocationCounter counter;
    for (std::int64_t k = kWarmUpTicks; k < kWarmUpTicks + kMeasuredTicks; ++k) {
      context.SetTick(k, static_cast<double>(k) * dt);
      diagram.EvaluateOutputs(context);
      diagram.ApplyDiscreteUpdates(context);
    }
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0) << "heap allocations in " << kMeasuredTicks << " controller ticks";
  // The measured ticks did run the GP's prediction, window slide and hyperparameter step.
  EXPECT_EQ(HyperparameterUpdates(*gp, context) - updates_before, 2 * kMeasuredTicks);
  EXPECT_TRUE(context.output(diagram.GetBlock("gp").output("psi")).allFinite());
}

TEST(ControllerAllocationTest, SimulatorStepWithPlantIntegrationDoesNotAllocate) {
  const PlanarScenario scenario(GpConstConfig());
  const GaussianProcessErrorModel* gp = scenario.error_model();
  ASSERT_NE(gp, nullptr);
  SimulatorOptions options;
  options.integrator = GpConstConfig().integrator;
  Simulator simulator(scenario.diagram(), options);
  scenario.SetInitialConditions(simulator.context());
  simulator.Initialize();
  for (int k = 0; k < kWarmUpTicks; ++k) simulator.Step();
  ASSERT_EQ(gp->WindowCount(simulator.context()), 50);
  const std::int64_t steps_before = simulator.integrator_statistics().steps;

  std::int64_t allocations = 0;
  {
    idlearn::testing::ScopedAllocationCounter counter;
    for (int k = 0; k < kMeasuredTicks; ++k) simulator.Step();
    allocations = counter.count();
  }
  if (allocations != 0) {
    std::cerr << "[ controller_allocation ] Simulator::Step allocated " << allocations << " times in " << kMeasuredTicks
              << " ticks (" << static_cast<double>(allocations) / kMeasuredTicks << " per tick)\n";
  }
  EXPECT_EQ(allocations, 0) << "heap allocations in " << kMeasuredTicks << " ticks of Simulator::Step";
  EXPECT_GT(simulator.integrator_statistics().steps, steps_before);  // the plant was integrated
  EXPECT_EQ(simulator.context().tick(), kWarmUpTicks + kMeasuredTicks);
}

/// The KUKA study's GP+CONST diagram on the fitted model with the inertia-weighted offset step, friction, all
/// noise, and a payload attached in the middle of the measured ticks: the whole Simulator::Step (controller,
/// 7-joint GP with 21-D inputs, Simbody arm integrated by SUNDIALS), with the GP in the given mode.
void ExpectKukaTickDoesNotAllocate(int hyperparameter_period_ticks, int worker_threads) {
  KukaConfig config;
  config.variant = ControllerVariant::kGpConst;
  config.model_urdf = "kuka_lwr4_fitted";
  config.payload_mass_kg = 1.0;
  config.payload_attach_time_sec = 0.001 * (kWarmUpTicks + kMeasuredTicks / 2);
  config.gp.hyperparameter_period_ticks = hyperparameter_period_ticks;
  config.gp.worker_threads = worker_threads;
  const KukaScenario scenario(config);
  const auto* gp = dynamic_cast<const GaussianProcessErrorModel*>(&scenario.diagram().GetBlock("gp"));
  ASSERT_NE(gp, nullptr);
  SimulatorOptions options;
  options.integrator = config.integrator;
  Simulator simulator(scenario.diagram(), options);
  scenario.SetInitialConditions(simulator.context());
  simulator.Initialize();
  for (int k = 0; k < kWarmUpTicks; ++k) simulator.Step();
  ASSERT_EQ(gp->WindowCount(simulator.context()), 50);
  const std::int64_t updates_before = HyperparameterUpdates(*gp, simulator.context());

  std::int64_t allocations = 0;
  {
    idlearn::testing::ScopedAllocationCounter counter;
    for (int k = 0; k < kMeasuredTicks; ++k) simulator.Step();
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0) << "heap allocations in " << kMeasuredTicks << " ticks of the KUKA diagram (period "
                            << hyperparameter_period_ticks << ", " << worker_threads << " worker threads)";
  // The paper's algorithm steps all 7 joints every tick; the amortised mode one joint in k per tick on average.
  const std::int64_t steps = HyperparameterUpdates(*gp, simulator.context()) - updates_before;
  if (hyperparameter_period_ticks == 1) {
    EXPECT_EQ(steps, 7 * kMeasuredTicks);
  } else {
    EXPECT_NEAR(static_cast<double>(steps), 7.0 * kMeasuredTicks / hyperparameter_period_ticks, 7.0);
  }
  EXPECT_TRUE(simulator.context().output(gp->output("psi")).allFinite());
}

TEST(ControllerAllocationTest, KukaTickWithGpOnSevenJointsAndPayloadAttachDoesNotAllocate) {
  ExpectKukaTickDoesNotAllocate(1, 1);
}

TEST(ControllerAllocationTest, KukaTickDoesNotAllocateInTheAmortisedModeNorWithWorkerThreads) {
  ExpectKukaTickDoesNotAllocate(10, 1);
  ExpectKukaTickDoesNotAllocate(1, 2);
  ExpectKukaTickDoesNotAllocate(10, 2);
}

}  // namespace
}  // namespace idlearn
