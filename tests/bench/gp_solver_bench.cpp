// The GP's solver-level work of one control tick (SquaredExponentialGp and UpdateSmoothedHyperparameters,
// no framework): squared distances of the data window, one smoothed hyperparameter update (1 gradient step)
// and one prediction, for windows of N in {25, 50, 100} points and inputs of dimension D = 6 (q, qdot, qddot
// of a 2-joint arm) or D = 21 (7 joints); the 7-joint arm's whole GP step (BM_GpSevenJointTick, N in
// {50, 200}); and its components (Fit, gradient, distance matrix) for attribution.
// BM_GpFitChangedPoint is the amortised mode's tick between hyperparameter steps (O(N^2) fit updates of 1 or 7
// joints, N in {200, 1000}) over a fixed 100 iterations, the unit to compare builds by under callgrind.
// Each other benchmark repeats 5 times and reports mean / median / stddev / max; the window slides along a
// recorded trajectory so that accepted and rejected updates both occur.
// The block-level tick (GaussianProcessErrorModel in a diagram, against the dense reference) is in
// gp_tick_bench.cpp.

#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "solvers/hyperparameter_update.h"
#include "solvers/squared_exponential_gp.h"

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

/// One tick of an arm's GPs in the paper's mode, solver level: one shared distance matrix of the window (D = 3
/// joints), then for each joint one smoothed hyperparameter update (Fit and gradient at N points) and a prediction.
void RunArmTick(benchmark::State& state, int joints) {
  const int n = static_cast<int>(state.range(0));
  const Trajectory trajectory = MakeTrajectory(3 * joints, n + kSlidingSteps + 1);
  const HyperparameterUpdateSettings settings = BenchSettings();
  std::vector<SquaredExponentialGp> gps(joints, SquaredExponentialGp(n));
  std::vector<GpHyperparameters> smoothed(joints, GpHyperparameters{0.1, 0.5, 2.0});
  Eigen::MatrixXd distances(n, n);
  Eigen::VectorXd to_query(n);
  int window = 0;
  for (auto _ : state) {
    const auto inputs = trajectory.inputs.middleCols(window, n);
    SquaredExponentialGp::ComputeSquaredDistances(inputs, distances);
    SquaredExponentialGp::ComputeSquaredDistancesToPoint(inputs, trajectory.inputs.col(window + n), to_query);
    for (int j = 0; j < joints; ++j) {
      UpdateSmoothedHyperparameters(distances, trajectory.targets.col(j).segment(window, n), settings, &smoothed[j],
                                    &gps[j]);
      benchmark::DoNotOptimize(gps[j].Predict(to_query));
    }
    window = (window + 1) % kSlidingSteps;
  }
}

/// The planar arm's full tick (2 joints).
void BM_GpPlanarTick(benchmark::State& state) { RunArmTick(state, kJointsPlanar); }

/// The paper's mode for the 7-joint arm (D = 21).
void BM_GpSevenJointTick(benchmark::State& state) { RunArmTick(state, 7); }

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

/// The amortised mode's tick between hyperparameter steps, solver level: the window of N points (D = 21) slides
/// by one point (its slot stepping by 37, so that the 100 iterations sample the whole window), the distance
/// matrix's row and column are updated, and each joint's fit follows in O(N^2)
/// (FitChangedPoint). A fixed number of iterations, so that instruction counts (callgrind) compare builds.
void BM_GpFitChangedPoint(benchmark::State& state) {
  const int joints = static_cast<int>(state.range(0));
  const int n = static_cast<int>(state.range(1));
  constexpr int kDimension = 21;
  constexpr int kSlotStride = 37;  // coprime to N: a short run replaces slots spread over the window, as N ticks do
  const int samples = 2 * n + static_cast<int>(state.max_iterations);
  const Trajectory trajectory = MakeTrajectory(kDimension, samples);
  Eigen::MatrixXd inputs = trajectory.inputs.leftCols(n);
  Eigen::MatrixXd targets = trajectory.targets.topRows(n);
  Eigen::MatrixXd distances(n, n);
  SquaredExponentialGp::ComputeSquaredDistances(inputs, distances);
  const GpHyperparameters theta{0.05, 0.5, 1.5};
  std::vector<SquaredExponentialGp> gps;
  for (int k = 0; k < joints; ++k) {
    gps.emplace_back(n);
    gps[k].Fit(distances, targets.col(k), theta);
  }
  Eigen::VectorXd column(n);
  int tick = 0;
  for (auto _ : state) {
    const int slot = (tick * kSlotStride) % n;
    const int sample = n + tick % (samples - n);
    inputs.col(slot) = trajectory.inputs.col(sample);
    targets.row(slot) = trajectory.targets.row(sample).head(targets.cols());
    SquaredExponentialGp::ComputeSquaredDistancesToPoint(inputs, inputs.col(slot), column);
    distances.col(slot) = column;
    distances.row(slot) = column.transpose();
    for (int k = 0; k < joints; ++k) {
      benchmark::DoNotOptimize(gps[k].FitChangedPoint(distances, targets.col(k), theta, slot));
    }
    ++tick;
  }
  std::int64_t updates = 0;
  for (const SquaredExponentialGp& gp : gps) updates += gp.factor_updates();
  state.counters["factor_updates"] = static_cast<double>(updates);
}

void Configure(benchmark::internal::Benchmark* benchmark) {
  benchmark->Unit(benchmark::kMicrosecond)->MinTime(0.1)->Repetitions(5)->ReportAggregatesOnly(true);
  benchmark->ComputeStatistics("max",
                               [](const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); });
}

BENCHMARK(BM_GpJointTick)->ArgNames({"N", "D"})->ArgsProduct({{25, 50, 100}, {6, 21}})->Apply(Configure);
BENCHMARK(BM_GpPlanarTick)->ArgName("N")->Arg(25)->Arg(50)->Arg(100)->Apply(Configure);
BENCHMARK(BM_GpSevenJointTick)->ArgName("N")->Arg(50)->Arg(200)->Apply(Configure);
BENCHMARK(BM_GpFit)->ArgName("N")->Arg(25)->Arg(50)->Arg(100)->Apply(Configure);
BENCHMARK(BM_GpGradient)->ArgName("N")->Arg(25)->Arg(50)->Arg(100)->Apply(Configure);
BENCHMARK(BM_GpFitChangedPoint)
    ->ArgNames({"joints", "N"})
    ->ArgsProduct({{1, 7}, {200, 1000}})
    ->Iterations(100)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_GpSquaredDistances)->ArgNames({"N", "D"})->ArgsProduct({{50}, {6, 21}})->Apply(Configure);

}  // namespace
}  // namespace idlearn
