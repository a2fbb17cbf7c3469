// One 1 ms step (Simulator::Step: plant outputs and the integration of the arm over the tick) of the KUKA
// LWR 4+ plant with its true-arm friction, for several integrator settings, and the accuracy of each setting.
//
// The arm's states and held torques are recorded once from the KUKA study itself (kuka_single's policy I,
// CONST, learning rate 0.01, 4 s = 4000 ticks, default integrator): the LQR sequencer moves the arm between
// goals and holds it, so joint velocities cross zero and rest in the steep stiction band of the friction.
// KukaPlantStep: each repetition is one iteration = one tick: it sets the recorded state and torque of the
// next tick and steps once, so the repetitions cover the same 4000 ticks for every setting and the statistics
// (median, p99, p99.9, max over the repetitions) are those of single ticks. Counters: integrator steps and
// right-hand-side evaluations per tick (their means over the repetitions). KukaPlantAccuracy: against a tight reference
// (ARKODE Dormand-Prince, tolerances 1e-12): the largest position (rad) and velocity (rad/s) difference after one tick
// over the 4000 recorded ticks, and the largest position difference over a 1 s open-loop replay of the recorded torques
// from the recorded start.

#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "blocks/framework/block.h"
#include "blocks/framework/context.h"
#include "blocks/framework/diagram.h"
#include "blocks/framework/diagram_builder.h"
#include "blocks/framework/simulator.h"
#include "diagrams/kuka/kuka_config.h"
#include "diagrams/kuka/kuka_scenario.h"
#include "plants/chain_plant.h"
#include "solvers/ode_integrator.h"

namespace idlearn {
namespace {

constexpr int kJoints = 7;
constexpr int kTicks = 4000;
constexpr int kReplayTicks = 1000;
constexpr double kTickSec = 1e-3;

/// Output "value": the torque the benchmark writes into `*torque` before each step.
class HeldTorque final : public Block {
 public:
  explicit HeldTorque(const Eigen::VectorXd* torque) {
    DeclareOutputPort(
        "value", kJoints, [torque](const BlockContext&, VectorView out) { out = *torque; }, DependsOn::Nothing());
  }
};

struct Recording {
  RigidBodyChain chain;
  ChainPlant::Params params;
  std::vector<Eigen::VectorXd> states;   // x_k = (q, qdot) at tick k
  std::vector<Eigen::VectorXd> torques;  // tau_k held over tick k
};

const Recording& SharedRecording() {
  static const Recording recording = [] {
    KukaConfig config;
    config.variant = ControllerVariant::kConst;
    config.learning_rate = 0.01;
    config.duration_sec = kTicks * kTickSec;
    const KukaScenario scenario(config);
    const Diagram& diagram = scenario.diagram();
    const auto& plant = dynamic_cast<const ChainPlant&>(diagram.GetBlock("arm"));
    const OutputPort torque = diagram.source_of(plant.tau_input());
    SimulatorOptions options;
    options.integrator = config.integrator;
    Simulator simulator(diagram, options);
    scenario.SetInitialConditions(simulator.context());
    simulator.Initialize();
    Recording result;
    result.chain = plant.chain();
    result.params = plant.params();
    for (int k = 0; k < kTicks; ++k) {
      result.states.emplace_back(simulator.context().continuous_state(plant));
      result.torques.emplace_back(simulator.context().output(torque));
      simulator.Step();
    }
    return result;
  }();
  return recording;
}

/// The recorded arm (with its friction), driven by HeldTorque.
struct Rig {
  Rig() {
    const Recording& recording = SharedRecording();
    DiagramBuilder builder;
    auto& source = builder.Add<HeldTorque>("tau", &torque);
    plant = &builder.Add<ChainPlant>("arm", recording.chain, recording.params);
    builder.Connect(source.output("value"), plant->tau_input());
    diagram = std::make_unique<Diagram>(builder.Build());
  }
  Eigen::VectorXd torque = Eigen::VectorXd::Zero(kJoints);
  ChainPlant* plant = nullptr;
  std::unique_ptr<Diagram> diagram;
};

Rig& SharedRig() {
  static Rig rig;
  return rig;
}

SimulatorOptions Options(const IntegratorSettings& settings) {
  SimulatorOptions options;
  options.tick_period_sec = kTickSec;
  options.integrator = settings;
  return options;
}

IntegratorSettings Settings(IntegratorKind kind, double relative_tolerance, double absolute_tolerance) {
  IntegratorSettings settings;
  settings.kind = kind;
  settings.relative_tolerance = relative_tolerance;
  settings.absolute_tolerance = absolute_tolerance;
  return settings;
}

/// One Simulator per setting for all its repetitions (a Context builds a Simbody system: not per tick).
struct Runner {
  IntegratorSettings settings;
  std::unique_ptr<Simulator> simulator;
  int next_tick = 0;
  IntegratorStatistics last;
};

void BM_KukaPlantStep(benchmark::State& state, Runner* runner_pointer) {
  const Recording& recording = SharedRecording();
  Rig& rig = SharedRig();
  Runner& runner = *runner_pointer;
  if (!runner.simulator) {
    runner.simulator = std::make_unique<Simulator>(*rig.diagram, Options(runner.settings));
    runner.simulator->Initialize();
  }
  Simulator& simulator = *runner.simulator;
  std::int64_t ticks = 0;
  for (auto _ : state) {
    state.PauseTiming();
    const int k = runner.next_tick;
    runner.next_tick = (k + 1) % kTicks;
    simulator.context().SetContinuousState(*rig.plant, recording.states[k]);
    rig.torque = recording.torques[k];
    state.ResumeTiming();
    simulator.Step();
    ++ticks;
  }
  const IntegratorStatistics now = simulator.integrator_statistics();
  state.counters["steps"] = static_cast<double>(now.steps - runner.last.steps) / static_cast<double>(ticks);
  state.counters["rhs"] =
      static_cast<double>(now.rhs_evaluations - runner.last.rhs_evaluations) / static_cast<double>(ticks);
  runner.last = now;
}

/// x after one tick from each recorded state, and the q of the open-loop replay, for `settings`.
struct Solution {
  std::vector<Eigen::VectorXd> after_tick;
  std::vector<Eigen::VectorXd> replay_q;
};

Solution Solve(const IntegratorSettings& settings) {
  const Recording& recording = SharedRecording();
  Rig& rig = SharedRig();
  Simulator simulator(*rig.diagram, Options(settings));
  simulator.Initialize();
  Solution solution;
  for (int k = 0; k < kTicks; ++k) {
    simulator.context().SetContinuousState(*rig.plant, recording.states[k]);
    rig.torque = recording.torques[k];
    simulator.Step();
    solution.after_tick.emplace_back(simulator.context().continuous_state(*rig.plant));
  }
  simulator.context().SetContinuousState(*rig.plant, recording.states[0]);
  for (int k = 0; k < kReplayTicks; ++k) {
    rig.torque = recording.torques[k];
    simulator.Step();
    solution.replay_q.emplace_back(rig.plant->GetPositions(simulator.context()));
  }
  return solution;
}

void BM_KukaPlantAccuracy(benchmark::State& state, IntegratorSettings settings) {
  static const Solution reference = Solve([] {
    IntegratorSettings tight;
    tight.relative_tolerance = 1e-12;
    tight.absolute_tolerance = 1e-12;
    return tight;
  }());
  Solution solution;
  for (auto _ : state) solution = Solve(settings);
  double tick_q = 0.0, tick_qdot = 0.0, replay_q = 0.0;
  for (int k = 0; k < kTicks; ++k) {
    const Eigen::VectorXd difference = (solution.after_tick[k] - reference.after_tick[k]).cwiseAbs();
    tick_q = std::max(tick_q, difference.head(kJoints).maxCoeff());
    tick_qdot = std::max(tick_qdot, difference.tail(kJoints).maxCoeff());
  }
  for (int k = 0; k < kReplayTicks; ++k) {
    replay_q = std::max(replay_q, (solution.replay_q[k] - reference.replay_q[k]).cwiseAbs().maxCoeff());
  }
  state.counters["tick_q_err"] = tick_q;
  state.counters["tick_qdot_err"] = tick_qdot;
  state.counters["replay_1s_q_err"] = replay_q;
}

double Percentile(const std::vector<double>& values, double p) {
  std::vector<double> sorted = values;
  std::sort(sorted.begin(), sorted.end());
  const double position = p * static_cast<double>(sorted.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, sorted.size() - 1);
  return sorted[below] + (position - static_cast<double>(below)) * (sorted[above] - sorted[below]);
}

void Register(const char* name, const IntegratorSettings& settings) {
  static std::vector<std::unique_ptr<Runner>> runners;
  runners.push_back(std::make_unique<Runner>());
  runners.back()->settings = settings;
  benchmark::RegisterBenchmark((std::string("KukaPlantStep/") + name).c_str(), BM_KukaPlantStep, runners.back().get())
      ->Iterations(1)
      ->Repetitions(kTicks)
      ->ReportAggregatesOnly(true)
      ->ComputeStatistics("p50", [](const std::vector<double>& v) { return Percentile(v, 0.50); })
      ->ComputeStatistics("p99", [](const std::vector<double>& v) { return Percentile(v, 0.99); })
      ->ComputeStatistics("p999", [](const std::vector<double>& v) { return Percentile(v, 0.999); })
      ->ComputeStatistics("max", [](const std::vector<double>& v) { return Percentile(v, 1.0); })
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark((std::string("KukaPlantAccuracy/") + name).c_str(), BM_KukaPlantAccuracy, settings)
      ->Iterations(1)
      ->Unit(benchmark::kMillisecond);
}

const bool registered = [] {
  Register("arkode_dp_1e-8", Settings(IntegratorKind::kArkodeExplicit, 1e-8, 1e-8));
  Register("arkode_dp_1e-7", Settings(IntegratorKind::kArkodeExplicit, 1e-7, 1e-7));
  Register("arkode_dp_1e-6", Settings(IntegratorKind::kArkodeExplicit, 1e-6, 1e-6));
  Register("cvode_bdf_1e-8", Settings(IntegratorKind::kCvodeBdf, 1e-8, 1e-8));
  Register("cvode_bdf_1e-6", Settings(IntegratorKind::kCvodeBdf, 1e-6, 1e-6));
  return true;
}();

}  // namespace
}  // namespace idlearn
