// One control tick (Simulator::Step: outputs, updates, plant integration) of the planar study's diagram,
// for each controller variant, after the GP window has filled. Report with
// --benchmark_repetitions=N --benchmark_report_aggregates_only=true for medians and spread; the p50/p99/max
// counters are per-tick wall-time percentiles within one repetition.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "blocks/framework/simulator.h"
#include "diagrams/planar/planar_scenario.h"
#include "solvers/percentiles.h"

namespace {

using idlearn::ControllerVariant;

void BM_PlanarTick(benchmark::State& state) {
  idlearn::PlanarConfig config;
  config.variant = static_cast<ControllerVariant>(state.range(0));
  config.noise_std = 1e-4;
  config.learning_rate = 0.5;
  const idlearn::PlanarScenario scenario(config);
  idlearn::Simulator simulator(scenario.diagram());
  scenario.SetInitialConditions(simulator.context());
  simulator.Initialize();
  for (int k = 0; k < 60; ++k) simulator.Step();  // fill the GP window
  int ticks = 60;
  std::vector<double> tick_us;
  tick_us.reserve(1 << 20);
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    simulator.Step();
    if (tick_us.size() < tick_us.capacity()) {
      tick_us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count());
    }
    if (++ticks == 500) {  // stay within the 5 s trajectory the scenario is tuned for
      state.PauseTiming();
      scenario.SetInitialConditions(simulator.context());
      simulator.Initialize();
      for (int k = 0; k < 60; ++k) simulator.Step();
      ticks = 60;
      state.ResumeTiming();
    }
  }
  // Tail of the per-tick wall time over this run's iterations (Google Benchmark reports means/medians).
  const idlearn::SampleSummary tick = idlearn::SummarizeSamples(tick_us);
  state.counters["p50_us"] = tick.median;
  state.counters["p99_us"] = tick.p99;
  state.counters["p999_us"] = tick.p999;
  state.counters["max_us"] = tick.max;
  state.SetLabel(idlearn::VariantName(config.variant));
}
BENCHMARK(BM_PlanarTick)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

void BM_PlanarRun(benchmark::State& state) {
  idlearn::PlanarConfig config;
  config.variant = static_cast<ControllerVariant>(state.range(0));
  config.noise_std = 1e-4;
  for (auto _ : state) benchmark::DoNotOptimize(idlearn::PlanarScenario(config).Run().tracking_error_position);
  state.SetLabel(idlearn::VariantName(config.variant) + ", 500 ticks");
}
BENCHMARK(BM_PlanarRun)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

}  // namespace
