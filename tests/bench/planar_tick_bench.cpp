// One control tick (Simulator::Step: outputs, updates, plant integration) of the planar study's diagram,
// for each controller variant, after the GP window has filled. Report with
// --benchmark_repetitions=N --benchmark_report_aggregates_only=true for medians and spread.

#include <benchmark/benchmark.h>

#include "diagrams/planar_scenario.h"
#include "diagrams/simulator.h"

namespace {

using idlearn::ControllerVariant;

void BM_PlanarTick(benchmark::State& state) {
  idlearn::ScenarioConfig config;
  config.variant = static_cast<ControllerVariant>(state.range(0));
  config.noise_std = 1e-4;
  config.learning_rate = 0.5;
  const idlearn::PlanarScenario scenario(config);
  idlearn::Simulator simulator(scenario.diagram());
  scenario.SetInitialConditions(simulator.context());
  simulator.Initialize();
  for (int k = 0; k < 60; ++k) simulator.Step();  // fill the GP window
  int ticks = 60;
  for (auto _ : state) {
    simulator.Step();
    if (++ticks == 500) {  // stay within the 5 s trajectory the scenario is tuned for
      state.PauseTiming();
      scenario.SetInitialConditions(simulator.context());
      simulator.Initialize();
      for (int k = 0; k < 60; ++k) simulator.Step();
      ticks = 60;
      state.ResumeTiming();
    }
  }
  state.SetLabel(idlearn::VariantName(config.variant));
}
BENCHMARK(BM_PlanarTick)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

void BM_PlanarRun(benchmark::State& state) {
  idlearn::ScenarioConfig config;
  config.variant = static_cast<ControllerVariant>(state.range(0));
  config.noise_std = 1e-4;
  for (auto _ : state) benchmark::DoNotOptimize(idlearn::PlanarScenario(config).Run().tracking_error_position);
  state.SetLabel(idlearn::VariantName(config.variant) + ", 500 ticks");
}
BENCHMARK(BM_PlanarRun)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

}  // namespace
