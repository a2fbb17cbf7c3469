// GP work of one control tick: squared distances of the data window, one smoothed hyperparameter update
// (1 gradient step) and one prediction, for windows of N in {25, 50, 100} points and inputs of dimension
// D = 6 (q, qdot, qddot of a 2-joint arm) or D = 21 (7 joints).
// Each benchmark repeats 5 times and reports mean / median / stddev / max; the window slides along a
// recorded trajectory so that accepted and rejected updates both occur.
//
// Block level (BM_GpBlockTick7): one 1 kHz tick of the 7-joint GaussianProcessErrorModel (prediction,
// window slide, per-joint hyperparameter step) in a diagram, N in {25, 50, 100, 200}, D = 21, beside
// BM_GpReferenceTick7, a straightforward implementation of the same algorithm (dense rebuild from the raw
// inputs, one Eigen LLT per fit, K^-1 by solving against the identity, nothing reused between ticks): the
// ReferenceGpErrorModel of tests/reference_gp_error_model.h, which the block's tests compare against.
// Both report the per-tick median and p99 [us] of their own timings (counters median_us, p99_us).

#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <memory>
#include <random>
#include <vector>

#include "blocks/framework/block.h"
#include "blocks/framework/context.h"
#include "blocks/framework/diagram.h"
#include "blocks/framework/diagram_builder.h"
#include "blocks/gaussian_process_error_model.h"
#include "plants/chain_inverse_dynamics_model.h"
#include "plants/kuka_lwr4_model.h"
#include "solvers/hyperparameter_update.h"
#include "solvers/percentiles.h"
#include "solvers/squared_exponential_gp.h"
#include "tests/reference_gp_error_model.h"

namespace idlearn {
namespace {

constexpr int kSlidingSteps = 256;     // distinct windows cycled through
constexpr double kTickSeconds = 0.01;  // one sample per 10 ms control tick
constexpr int kJointsPlanar = 2;

/// A joint-space trajectory (q, qdot, qddot stacked, dimension x samples) and per-joint torque-error
/// targets (samples x joints, so that a window of one joint is a contiguous segment).
struct Trajectory {
  Eigen::MatrixXd inputs;
  Eigen::MatrixXd targets;
};

Trajectory MakeTrajectory(int dimension, int samples) {
  const int joints = dimension / 3;
  std::mt19937 rng(42);
  std::normal_distribution<double> noise(0.0, 1.0);
  Trajectory trajectory{Eigen::MatrixXd(dimension, samples), Eigen::MatrixXd(samples, joints)};
  for (int s = 0; s < samples; ++s) {
    const double t = s * kTickSeconds;
    for (int j = 0; j < joints; ++j) {
      const double w = 1.0 + 0.37 * j, phase = 0.5 * j, amplitude = 0.8;
      const double q = amplitude * std::sin(w * t + phase);
      const double qd = amplitude * w * std::cos(w * t + phase);
      const double qdd = -amplitude * w * w * std::sin(w * t + phase) + 0.05 * noise(rng);  // finite differences
      trajectory.inputs(j, s) = q;
      trajectory.inputs(joints + j, s) = qd;
      trajectory.inputs(2 * joints + j, s) = qdd;
      // Friction- and gravity-like modelling error plus measurement noise.
      trajectory.targets(s, j) = 0.3 * std::tanh(5.0 * qd) + 0.2 * std::sin(q) + 0.05 * qdd + 0.02 * noise(rng);
    }
  }
  return trajectory;
}

HyperparameterUpdateSettings BenchSettings() {
  HyperparameterUpdateSettings settings;
  settings.smoothing = 0.1;
  settings.gradient_steps = 1;
  settings.step_size = 0.5;
  return settings;
}

/// One joint: distances of the window + hyperparameter update + prediction at the next input.
void BM_GpJointTick(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int dimension = static_cast<int>(state.range(1));
  const Trajectory trajectory = MakeTrajectory(dimension, n + kSlidingSteps + 1);
  const HyperparameterUpdateSettings settings = BenchSettings();
  SquaredExponentialGp gp(n);
  Eigen::MatrixXd distances(n, n);
  Eigen::VectorXd to_query(n);
  GpHyperparameters smoothed{0.1, 0.5, 2.0};
  int window = 0;
  int accepted = 0;
  for (auto _ : state) {
    const auto inputs = trajectory.inputs.middleCols(window, n);
    SquaredExponentialGp::ComputeSquaredDistances(inputs, distances);
    accepted +=
        UpdateSmoothedHyperparameters(distances, trajectory.targets.col(0).segment(window, n), settings, &smoothed, &gp)
            .accepted;
    SquaredExponentialGp::ComputeSquaredDistancesToPoint(inputs, trajectory.inputs.col(window + n), to_query);
    benchmark::DoNotOptimize(gp.Predict(to_query));
    window = (window + 1) % kSlidingSteps;
  }
  state.counters["accept_rate"] =
      benchmark::Counter(static_cast<double>(accepted) / static_cast<double>(state.iterations()));
}

/// The planar arm's full tick: one shared distance matrix, then update + predict for both joints.
void BM_GpPlanarTick(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int dimension = 3 * kJointsPlanar;
  const Trajectory trajectory = MakeTrajectory(dimension, n + kSlidingSteps + 1);
  const HyperparameterUpdateSettings settings = BenchSettings();
  std::vector<SquaredExponentialGp> gps(kJointsPlanar, SquaredExponentialGp(n));
  std::vector<GpHyperparameters> smoothed(kJointsPlanar, GpHyperparameters{0.1, 0.5, 2.0});
  Eigen::MatrixXd distances(n, n);
  Eigen::VectorXd to_query(n);
  int window = 0;
  for (auto _ : state) {
    const auto inputs = trajectory.inputs.middleCols(window, n);
    SquaredExponentialGp::ComputeSquaredDistances(inputs, distances);
    SquaredExponentialGp::ComputeSquaredDistancesToPoint(inputs, trajectory.inputs.col(window + n), to_query);
    for (int j = 0; j < kJointsPlanar; ++j) {
      UpdateSmoothedHyperparameters(distances, trajectory.targets.col(j).segment(window, n), settings, &smoothed[j],
                                    &gps[j]);
      benchmark::DoNotOptimize(gps[j].Predict(to_query));
    }
    window = (window + 1) % kSlidingSteps;
  }
}

/// Components, for attribution: Fit alone, gradient alone, distance matrix alone.
void BM_GpFit(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Trajectory trajectory = MakeTrajectory(6, n);
  SquaredExponentialGp gp(n);
  Eigen::MatrixXd distances(n, n);
  SquaredExponentialGp::ComputeSquaredDistances(trajectory.inputs, distances);
  const Eigen::VectorXd targets = trajectory.targets.col(0);
  for (auto _ : state) benchmark::DoNotOptimize(gp.Fit(distances, targets, {0.05, 0.5, 1.5}));
}

void BM_GpGradient(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Trajectory trajectory = MakeTrajectory(6, n);
  SquaredExponentialGp gp(n);
  Eigen::MatrixXd distances(n, n);
  SquaredExponentialGp::ComputeSquaredDistances(trajectory.inputs, distances);
  const Eigen::VectorXd targets = trajectory.targets.col(0);
  gp.Fit(distances, targets, {0.05, 0.5, 1.5});
  for (auto _ : state) benchmark::DoNotOptimize(gp.LogLikelihoodGradient());
}

void BM_GpSquaredDistances(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Trajectory trajectory = MakeTrajectory(static_cast<int>(state.range(1)), n);
  Eigen::MatrixXd distances(n, n);
  for (auto _ : state) {
    SquaredExponentialGp::ComputeSquaredDistances(trajectory.inputs, distances);
    benchmark::DoNotOptimize(distances.data());
    benchmark::ClobberMemory();
  }
}

// ---- Block level: the 7-joint GaussianProcessErrorModel and a straightforward reference ----

constexpr int kJointsKuka = 7;
constexpr double kKukaTick = 0.001;
constexpr int kKukaSamples = 4000;  // 4 s of signals, cycled

/// The signals the KUKA study feeds the GP block: sinusoidal joint motion at 1 kHz, a noisy measured
/// acceleration, and the applied torque = model torque + friction/gravity-like error + noise.
struct KukaSignals {
  Eigen::MatrixXd q, qdot, qdd_desired, qdd_actual, tau;  // joints x samples
};

KukaSignals MakeKukaSignals(const InverseDynamicsModel& model) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  const int j = kJointsKuka, s = kKukaSamples;
  KukaSignals x{Eigen::MatrixXd(j, s), Eigen::MatrixXd(j, s), Eigen::MatrixXd(j, s), Eigen::MatrixXd(j, s),
                Eigen::MatrixXd(j, s)};
  for (int k = 0; k < s; ++k) {
    const double t = k * kKukaTick;
    for (int i = 0; i < j; ++i) {
      const double w = 1.0 + 0.3 * i, phase = 0.4 * i, amplitude = 0.5;
      x.q(i, k) = amplitude * std::sin(w * t + phase);
      x.qdot(i, k) = amplitude * w * std::cos(w * t + phase);
      x.qdd_desired(i, k) = -amplitude * w * w * std::sin(w * t + phase);
      x.qdd_actual(i, k) = x.qdd_desired(i, k) * 1.05 + 0.1 * noise(rng);
    }
  }
  std::unique_ptr<BlockWorkspace> workspace = model.MakeWorkspace();
  Eigen::VectorXd torque(j);
  for (int k = 0; k < s; ++k) {
    // tau[k] is what the point of tick k pairs with the acceleration measured at tick k + 1.
    model.CalcTorque(x.q.col(k), x.qdot.col(k), x.qdd_actual.col((k + 1) % s), torque, workspace.get());
    for (int i = 0; i < j; ++i) {
      x.tau(i, k) = torque(i) + 2.0 * std::tanh(20.0 * x.qdot(i, k)) + 0.5 * std::sin(x.q(i, k)) + 0.05 * noise(rng);
    }
  }
  return x;
}

/// Outputs column (tick mod samples) of the recorded signals.
class SignalSource final : public Block {
 public:
  explicit SignalSource(const KukaSignals& signals) : signals_(signals) {
    Declare("q", signals_.q);
    Declare("qdot", signals_.qdot);
    Declare("qdd_desired", signals_.qdd_desired);
    Declare("qdd_actual", signals_.qdd_actual);
    Declare("tau", signals_.tau);
  }

 private:
  void Declare(const char* name, const Eigen::MatrixXd& table) {
    const Eigen::MatrixXd* t = &table;
    DeclareOutputPort(
        name, kJointsKuka,
        [t](const BlockContext& c, VectorView out) { out = t->col(static_cast<int>(c.tick() % kKukaSamples)); },
        DependsOn::Nothing());
  }
  const KukaSignals& signals_;
};

GaussianProcessErrorModel::Params KukaGpParams(int n) {
  GaussianProcessErrorModel::Params params;  // as KukaConfig's defaults, window N
  params.window_size = n;
  params.min_points = n;
  params.prediction_smoothing = 0.1;
  params.hyperparameters.smoothing = 0.5;
  params.hyperparameters.step_size = 1.0;
  params.hyperparameters.lower.noise_std = 1e-2;
  params.initial = GpHyperparameters{1.0, 3.0, 3.0};
  return params;
}

using ::idlearn::testing::ReferenceGpErrorModel;  // the dense reference of tests/reference_gp_error_model.h

std::shared_ptr<const InverseDynamicsModel> KukaModel() {
  static const auto model = std::make_shared<const ChainInverseDynamicsModel>(KukaLwr4Chain());
  return model;
}

const KukaSignals& Signals() {
  static const KukaSignals signals = MakeKukaSignals(*KukaModel());
  return signals;
}

/// Times each iteration (one tick) with the steady clock; reports the median and p99 [us].
class TickTimer {
 public:
  explicit TickTimer(benchmark::State& state) : state_(state) {
    samples_.reserve(static_cast<std::size_t>(state.max_iterations));
  }
  void Start() { start_ = std::chrono::steady_clock::now(); }
  void Stop() {
    samples_.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start_).count());
  }
  ~TickTimer() {
    const SampleSummary summary = SummarizeSamples(samples_);
    state_.counters["median_us"] = summary.median;
    state_.counters["p99_us"] = summary.p99;
  }

 private:
  benchmark::State& state_;
  std::vector<double> samples_;
  std::chrono::steady_clock::time_point start_;
};

/// The 7-joint block in a diagram: EvaluateOutputs + ApplyDiscreteUpdates per tick, window full.
void BM_GpBlockTick7(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  DiagramBuilder builder;
  auto& source = builder.Add<SignalSource>("signals", Signals());
  auto& gp = builder.Add<GaussianProcessErrorModel>("gp", KukaModel(), KukaGpParams(n), kKukaTick);
  for (const char* port : {"q", "qdot", "qdd_desired", "qdd_actual", "tau"}) {
    builder.Connect(source.output(port), gp.input(port));
  }
  const Diagram diagram = builder.Build();
  std::unique_ptr<Context> context = diagram.CreateContext();
  std::int64_t tick = 0;
  const auto step = [&] {
    context->SetTick(tick, static_cast<double>(tick) * kKukaTick);
    diagram.EvaluateOutputs(*context);
    diagram.ApplyDiscreteUpdates(*context);
    ++tick;
  };
  while (tick < n + 10) step();
  const std::int64_t updates_before = gp.AcceptedUpdates(*context) + gp.RejectedUpdates(*context);
  const std::int64_t accepted_before = gp.AcceptedUpdates(*context);
  {
    TickTimer timer(state);
    for (auto _ : state) {
      timer.Start();
      step();
      timer.Stop();
    }
  }
  const double updates =
      static_cast<double>(gp.AcceptedUpdates(*context) + gp.RejectedUpdates(*context) - updates_before);
  state.counters["accept_rate"] = static_cast<double>(gp.AcceptedUpdates(*context) - accepted_before) / updates;
  state.counters["jitter"] = static_cast<double>(gp.JitterRecoveries(*context));
}

/// The same ticks through ReferenceGpErrorModel.
void BM_GpReferenceTick7(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const KukaSignals& x = Signals();
  ReferenceGpErrorModel reference(KukaModel(), KukaGpParams(n));
  int tick = 0;
  const auto step = [&] {
    const int c = tick % kKukaSamples;
    benchmark::DoNotOptimize(
        reference.Tick(x.q.col(c), x.qdot.col(c), x.qdd_desired.col(c), x.qdd_actual.col(c), x.tau.col(c)));
    ++tick;
  };
  while (tick < n + 10) step();
  const std::int64_t accepted_before = reference.accepted(),
                     updates_before = reference.accepted() + reference.rejected();
  {
    TickTimer timer(state);
    for (auto _ : state) {
      timer.Start();
      step();
      timer.Stop();
    }
  }
  state.counters["accept_rate"] = static_cast<double>(reference.accepted() - accepted_before) /
                                  static_cast<double>(reference.accepted() + reference.rejected() - updates_before);
}

void Configure(benchmark::internal::Benchmark* benchmark) {
  benchmark->Unit(benchmark::kMicrosecond)->MinTime(0.1)->Repetitions(5)->ReportAggregatesOnly(true);
  benchmark->ComputeStatistics("max",
                               [](const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); });
}

BENCHMARK(BM_GpJointTick)->ArgNames({"N", "D"})->ArgsProduct({{25, 50, 100}, {6, 21}})->Apply(Configure);
BENCHMARK(BM_GpPlanarTick)->ArgName("N")->Arg(25)->Arg(50)->Arg(100)->Apply(Configure);
BENCHMARK(BM_GpFit)->ArgName("N")->Arg(25)->Arg(50)->Arg(100)->Apply(Configure);
BENCHMARK(BM_GpGradient)->ArgName("N")->Arg(25)->Arg(50)->Arg(100)->Apply(Configure);
BENCHMARK(BM_GpSquaredDistances)->ArgNames({"N", "D"})->ArgsProduct({{50}, {6, 21}})->Apply(Configure);
BENCHMARK(BM_GpBlockTick7)->ArgName("N")->Arg(25)->Arg(50)->Arg(100)->Arg(200)->Apply(Configure);
BENCHMARK(BM_GpReferenceTick7)->ArgName("N")->Arg(25)->Arg(50)->Arg(100)->Arg(200)->Apply(Configure);

}  // namespace
}  // namespace idlearn
