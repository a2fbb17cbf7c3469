#include "diagrams/cli/bench_tick_command.h"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <ostream>
#include <stdexcept>
#include <thread>
#include <vector>

#include "blocks/framework/diagram.h"
#include "blocks/framework/simulator.h"
#include "blocks/gaussian_process_error_model.h"
#include "blocks/rbd_feedforward.h"
#include "diagrams/cli/heap_allocation_counter.h"
#include "diagrams/cli/kuka_command.h"
#include "diagrams/cli/planar_command.h"
#include "diagrams/cli/scenario_kind.h"
#include "diagrams/config_error.h"
#include "diagrams/kuka/kuka_config_schema.h"
#include "diagrams/kuka/kuka_scenario.h"
#include "diagrams/planar/planar_config_schema.h"
#include "diagrams/planar/planar_scenario.h"
#include "solvers/kernel_isa.h"
#include "solvers/percentiles.h"

namespace idlearn {
namespace {

constexpr std::int64_t kWarmUpTicksAfterWindow = 100;  // past the window fill: every tick predicts and refits

/// The diagram of one run, ready to simulate.
struct BenchTarget {
  std::string kind, variant;
  double duration_sec = 0.0;
  const Diagram* diagram = nullptr;
  SimulatorOptions options;
  std::function<void(Context&)> set_initial_conditions;
};

/// The first block of type T in `diagram`, or null.
template <class T>
const T* FindBlock(const Diagram& diagram) {
  for (int i = 0; i < diagram.num_blocks(); ++i) {
    if (const auto* block = dynamic_cast<const T*>(&diagram.block(i))) return block;
  }
  return nullptr;
}

/// What the program was compiled with (the libraries are compiled with the same flags in one build).
void AddBuildFields(nlohmann::ordered_json& json) {
#if defined(NDEBUG)
  json["build_ndebug"] = true;
#else
  json["build_ndebug"] = false;
#endif
#if defined(__OPTIMIZE__)
  json["build_optimized"] = true;
#else
  json["build_optimized"] = false;
#endif
#if defined(__AVX512F__)
  json["build_simd"] = "avx512";
#elif defined(__AVX2__) && defined(__FMA__)
  json["build_simd"] = "avx2+fma";
#elif defined(__AVX__)
  json["build_simd"] = "avx";
#elif defined(__SSE2__)
  json["build_simd"] = "sse2";
#else
  json["build_simd"] = "none";
#endif
#if defined(__VERSION__)
  json["compiler"] = __VERSION__;
#endif
  json["gp_kernels_isa"] = KernelIsaName();  // chosen at run time from this CPU, whatever build_simd says
}

/// The processor's model name (Linux), empty if unknown.
std::string CpuModel() {
  std::ifstream cpuinfo("/proc/cpuinfo");
  std::string line;
  while (std::getline(cpuinfo, line)) {
    if (line.rfind("model name", 0) == 0) {
      const std::size_t colon = line.find(':');
      if (colon != std::string::npos) return line.substr(line.find_first_not_of(' ', colon + 1));
    }
  }
  return "";
}

void AddMachineFields(nlohmann::ordered_json& json) {
  json["hardware_threads"] = std::thread::hardware_concurrency();
  json["cpu_model"] = CpuModel();
  double load[1] = {0.0};
  if (getloadavg(load, 1) == 1) json["load_average_1min"] = load[0];  // > 0 when other work shares the machine
}

/// The GP's settings (null without a GP).
void AddGpFields(const GaussianProcessErrorModel* gp, nlohmann::ordered_json& json) {
  if (gp == nullptr) {
    json["window_size"] = nullptr;
    json["mode"] = "no_gp";
    json["hyperparameter_period_ticks"] = nullptr;
    json["worker_threads"] = nullptr;
    return;
  }
  const GaussianProcessErrorModel::Params& params = gp->params();
  json["window_size"] = params.window_size;
  // 1: the paper's algorithm (every joint's hyperparameter step at every tick); k > 1: amortised.
  json["mode"] = params.hyperparameter_period_ticks == 1 ? "paper" : "amortised";
  json["hyperparameter_period_ticks"] = params.hyperparameter_period_ticks;
  json["worker_threads"] = params.worker_threads;
  json["min_points"] = params.min_points;
  json["gradient_steps"] = params.hyperparameters.gradient_steps;
}

int RunBench(const BenchTarget& target, const std::string& name, std::int64_t ticks, std::ostream& out) {
  const Diagram& diagram = *target.diagram;
  const GaussianProcessErrorModel* gp = FindBlock<GaussianProcessErrorModel>(diagram);
  const RbdFeedforward* feedforward = FindBlock<RbdFeedforward>(diagram);
  const std::int64_t warm_up =
      (gp ? std::max(gp->params().window_size, gp->params().min_points) : 0) + kWarmUpTicksAfterWindow;

  const auto wall_start = std::chrono::steady_clock::now();
  Simulator simulator(diagram, target.options);
  target.set_initial_conditions(simulator.context());
  simulator.Initialize();
  for (std::int64_t k = 0; k < warm_up; ++k) simulator.Step();

  std::vector<double> controller_us(static_cast<std::size_t>(ticks)), integration_us(controller_us.size());
  std::int64_t allocations = 0;
  {
    HeapAllocationCounter counter;
    for (std::size_t k = 0; k < controller_us.size(); ++k) {
      const StepPhaseDurations durations = simulator.TimedStep();
      controller_us[k] = durations.controller_us();
      integration_us[k] = durations.integration_us;
    }
    allocations = counter.count();
  }
  const double wall_sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  const SampleSummary controller = SummarizeSamples(controller_us);
  const SampleSummary integration = SummarizeSamples(integration_us);

  nlohmann::ordered_json json;
  json["median_us"] = controller.median;
  json["p99_us"] = controller.p99;
  json["p999_us"] = controller.p999;
  json["max_us"] = controller.max;
  json["allocations_per_tick"] = static_cast<double>(allocations) / static_cast<double>(ticks);
  json["ticks"] = ticks;
  json["joints"] = feedforward ? feedforward->model().num_joints() : 0;
  AddGpFields(gp, json);
  json["scenario"] = name;
  json["kind"] = target.kind;
  json["variant"] = target.variant;
  json["warm_up_ticks"] = warm_up;
  json["tick_sec"] = simulator.tick_period_sec();
  json["simulated_sec"] = simulator.context().time_sec();
  json["scenario_duration_sec"] = target.duration_sec;
  json["plant_integration_median_us"] = integration.median;
  json["plant_integration_p99_us"] = integration.p99;
  json["wall_sec"] = wall_sec;
  AddBuildFields(json);
  AddMachineFields(json);
  out << json.dump() << "\n";
  return 0;
}

/// Times the diagram of `config`'s scenario (a KukaScenario or a PlanarScenario, which share this shape).
template <class Scenario, class Config>
int BenchFirstRun(const Config& config, const std::string& name, const std::string& kind, std::int64_t ticks,
                  std::ostream& out) {
  const Scenario scenario(config);
  BenchTarget target;
  target.kind = kind;
  target.variant = VariantName(config.variant);
  target.duration_sec = config.duration_sec;
  target.diagram = &scenario.diagram();
  target.options.integrator = config.integrator;
  target.set_initial_conditions = [&scenario](Context& context) { scenario.SetInitialConditions(context); };
  return RunBench(target, name, ticks, out);
}

}  // namespace

CLI::App* AddBenchTickCommand(CLI::App& app, BenchTickRequest& request) {
  CLI::App* command = app.add_subcommand(
      "bench-tick",
      "Time a scenario's control tick (first run of its sweep): warm up until the GP window is full, then time "
      "--ticks controller ticks (plant stepped between them, not timed) and print one JSON line");
  command->add_option("config", request.config, "Provided scenario name (see `idlearn list`) or YAML path")->required();
  command->add_option("--set", request.overrides, "Override a key, key=value in YAML syntax (repeatable)");
  command
      ->add_option("--ticks", request.ticks,
                   fmt::format("Timed controller ticks, integer in [{}, {}]", BenchTickRequest::kMinTicks,
                               BenchTickRequest::kMaxTicks))
      ->capture_default_str()
      ->check(CLI::Range(BenchTickRequest::kMinTicks, BenchTickRequest::kMaxTicks));
  return command;
}

int RunBenchTickCommand(const ScenarioDocument& document, const std::string& source, const BenchTickRequest& request,
                        std::ostream& out) {
  if (request.ticks < BenchTickRequest::kMinTicks || request.ticks > BenchTickRequest::kMaxTicks) {
    throw std::invalid_argument(fmt::format("--ticks {} is not an integer in [{}, {}]", request.ticks,
                                            BenchTickRequest::kMinTicks, BenchTickRequest::kMaxTicks));
  }
  const ScenarioKind& kind = ScenarioKindOf(document, source);
  if (kind.name == "kuka") {
    const KukaScenarioFile file = LoadKukaScenarioFile(document, source);
    return BenchFirstRun<KukaScenario>(ExpandSweep(KukaConfigSchema(), file).front(), file.name, kind.name,
                                       request.ticks, out);
  }
  if (kind.name == "planar") {
    const PlanarScenarioFile file = LoadPlanarScenarioFile(document, source);
    return BenchFirstRun<PlanarScenario>(ExpandSweep(PlanarConfigSchema(), file).front(), file.name, kind.name,
                                         request.ticks, out);
  }
  throw ConfigError(source + ": bench-tick times scenarios of kind kuka or planar, this one is of kind '" + kind.name +
                    "'");
}

}  // namespace idlearn
