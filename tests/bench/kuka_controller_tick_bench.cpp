// The full controller tick of the KUKA study's diagram (7 joints: LQR policy sequencer, rigid-body feedforward,
// encoder and acceleration noise, finite differences, offset adapter, GP error model, torque sum) WITHOUT the
// plant's integration: the diagram of kuka_single (fitted baseline model) is simulated with
// Simulator::TimedStep(), which times the discrete updates and the output evaluation apart from the arm's
// integration; the benchmark's time (manual) is the controller's share only. The GP window is filled before
// timing (N + 100 untimed ticks); past the policy's goals the arm holds its last one.
// Counters: per-tick median_us, p99_us, p999_us, max_us of the controller, and plant_median_us (the untimed
// integration of the same ticks, for scale). GP+CONST in the paper's mode and the amortised one (period:10 =
// gp.hyperparameter_period_ticks), with 1 or 2 worker threads (workers:2 = gp.worker_threads).

#include <benchmark/benchmark.h>

#include <cstdint>
#include <string>

#include "blocks/framework/simulator.h"
#include "diagrams/kuka/kuka_config.h"
#include "diagrams/kuka/kuka_scenario.h"
#include "tests/bench/tick_timer.h"

namespace idlearn {
namespace {

constexpr std::int64_t kWarmUpAfterWindow = 100;

KukaConfig Config(ControllerVariant variant, int window_size, int hyperparameter_period_ticks = 1,
                  int worker_threads = 1) {
  KukaConfig config;  // kuka_single: policy I, learning rate 0.01, the fitted baseline
  config.variant = variant;
  config.learning_rate = 0.01;
  config.model_urdf = "kuka_lwr4_fitted";
  config.gp.window_size = window_size;
  config.gp.min_points = window_size;
  config.gp.hyperparameter_period_ticks = hyperparameter_period_ticks;
  config.gp.worker_threads = worker_threads;
  return config;
}

void BM_KukaControllerTick(benchmark::State& state, KukaConfig config) {
  const KukaScenario scenario(config);
  SimulatorOptions options;
  options.integrator = config.integrator;
  Simulator simulator(scenario.diagram(), options);
  scenario.SetInitialConditions(simulator.context());
  simulator.Initialize();
  const std::int64_t warm_up = config.gp.window_size + kWarmUpAfterWindow;
  for (std::int64_t k = 0; k < warm_up; ++k) simulator.Step();
  bench::TickTimer controller(state), plant(state, "plant_");
  for (auto _ : state) {
    const StepPhaseDurations durations = simulator.TimedStep();
    state.SetIterationTime(durations.controller_us() * 1e-6);
    controller.Add(durations.controller_us());
    plant.Add(durations.integration_us);
  }
  std::string label = VariantName(config.variant);
  if (config.variant == ControllerVariant::kGpConst) {
    const int period = config.gp.hyperparameter_period_ticks;
    label += ", N=" + std::to_string(config.gp.window_size) +
             (period == 1 ? ", paper" : ", amortised k=" + std::to_string(period)) +
             ", workers=" + std::to_string(config.gp.worker_threads);
  }
  state.SetLabel(label);
}

void Register(const std::string& name, const KukaConfig& config) {
  benchmark::RegisterBenchmark(("BM_KukaControllerTick/" + name).c_str(), BM_KukaControllerTick, config)
      ->UseManualTime()
      ->MinTime(0.5)
      ->Unit(benchmark::kMicrosecond);
}

const bool registered = [] {
  Register("GP+CONST/N:50", Config(ControllerVariant::kGpConst, 50));
  Register("GP+CONST/N:50/period:10", Config(ControllerVariant::kGpConst, 50, 10));
  Register("GP+CONST/N:50/workers:2", Config(ControllerVariant::kGpConst, 50, 1, 2));
  Register("GP+CONST/N:200", Config(ControllerVariant::kGpConst, 200));
  Register("GP+CONST/N:200/workers:2", Config(ControllerVariant::kGpConst, 200, 1, 2));
  Register("GP+CONST/N:200/period:10", Config(ControllerVariant::kGpConst, 200, 10));
  Register("CONST", Config(ControllerVariant::kConst, 50));
  Register("NONE", Config(ControllerVariant::kNone, 50));
  return true;
}();

}  // namespace
}  // namespace idlearn
