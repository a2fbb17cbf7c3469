// One 1 kHz tick of the GP error model (prediction, window slide, per-joint hyperparameter step), block level:
// BM_GpBlockTick runs GaussianProcessErrorModel in a diagram (EvaluateOutputs + ApplyDiscreteUpdates per tick)
// for 1 joint (inputs D = 3) and 7 joints (the KUKA arm's model, D = 21), windows N in {25, ..., 1000}, in the
// paper's mode (period:1, every joint's hyperparameter step at every tick) and the amortised mode (period:10, 20,
// 100, Params::hyperparameter_period_ticks: a joint's step every that many ticks, an O(N^2) fit update between), for
// 7 joints also with the joints spread over a worker pool (workers:2 = Params::worker_threads; real time);
// BM_GpReferenceTick runs the same ticks through a straightforward implementation of the same algorithm (dense
// rebuild from the raw inputs, one Eigen LLT per fit, K^-1 by solving against the identity, nothing reused
// between ticks: ReferenceGpErrorModel of tests/reference_gp_error_model.h, which the block's tests compare
// against; it is the paper's mode). Each (joints, N) runs the reference first, then the block in both modes, in
// the same process; the block's rows carry the speed-up counters speedup_median (reference median / block
// median) and speedup_p99, and reference_median_us.
//
// Both start from the same full window (ticks 0..N-1 of the recorded signals, put into the window directly:
// filling it tick by tick would refit N times, hours for the reference at N = 1000), then run a few untimed
// ticks, then the timed ones. Counters: per-tick median_us, p99_us, p999_us, max_us, and accept_rate (share
// of accepted hyperparameter steps). The reference runs a fixed small number of ticks (ReferenceTicks(): 2 at
// N = 1000), its tails are therefore coarse.

#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "blocks/framework/context.h"
#include "blocks/framework/diagram.h"
#include "blocks/framework/diagram_builder.h"
#include "blocks/gaussian_process_error_model.h"
#include "blocks/models/diagonal_inertia_model.h"
#include "plants/chain_inverse_dynamics_model.h"
#include "plants/kuka_lwr4_model.h"
#include "solvers/percentiles.h"
#include "tests/bench/joint_signals.h"
#include "tests/bench/tick_timer.h"
#include "tests/reference_gp_error_model.h"

namespace idlearn {
namespace {

using bench::JointSignals;
using bench::kSignalTickSec;
using ::idlearn::testing::ReferenceGpErrorModel;

constexpr int kWholeRoundWindow = 200;    // from this N on, an amortised row times N ticks (see registered)
constexpr int kBlockSteadyTicks = 3;      // untimed ticks after the window is filled (the first refits fully)
constexpr int kReferenceSteadyTicks = 1;  // the reference reuses nothing: one tick is as any other

std::shared_ptr<const InverseDynamicsModel> Model(int joints) {
  static const std::shared_ptr<const InverseDynamicsModel> kuka =
      std::make_shared<const ChainInverseDynamicsModel>(KukaLwr4Chain());
  static const std::shared_ptr<const InverseDynamicsModel> one =
      std::make_shared<const DiagonalInertiaModel>(Eigen::VectorXd::Ones(1));
  return joints == 1 ? one : kuka;
}

const JointSignals& Signals(int joints) {
  static const JointSignals kuka(*Model(7)), one(*Model(1));
  return joints == 1 ? one : kuka;
}

GaussianProcessErrorModel::Params GpParams(int n, int hyperparameter_period_ticks = 1, int worker_threads = 1) {
  GaussianProcessErrorModel::Params params;  // as KukaConfig's defaults, window N
  params.window_size = n;
  params.hyperparameter_period_ticks = hyperparameter_period_ticks;
  params.worker_threads = worker_threads;
  params.min_points = n;
  params.prediction_smoothing = 0.1;
  params.hyperparameters.smoothing = 0.5;
  params.hyperparameters.step_size = 1.0;
  params.hyperparameters.lower.noise_std = 0.05;
  params.initial = GpHyperparameters{1.0, 3.0, 3.0};
  return params;
}

/// The points and targets of ticks 0..n-1 as the GP forms them: x_k = (q_k, qdot_k, qdd_actual_{k+1}),
/// y_k = tau_k - tau_model(x_k).
struct Window {
  std::vector<Eigen::VectorXd> points, targets;
};

Window MakeWindow(int joints, int n) {
  const JointSignals& x = Signals(joints);
  const auto model = Model(joints);
  std::unique_ptr<BlockWorkspace> workspace = model->MakeWorkspace();
  Window window;
  Eigen::VectorXd point(3 * joints), torque(joints);
  for (int k = 0; k < n; ++k) {
    point << x.q.col(k), x.qdot.col(k), x.qdd_actual.col(k + 1);
    model->CalcTorque(x.q.col(k), x.qdot.col(k), x.qdd_actual.col(k + 1), torque, workspace.get());
    window.points.push_back(point);
    window.targets.push_back(x.tau.col(k) - torque);
  }
  return window;
}

/// The first timed tick of a run that starts at tick n + 1 and ticks `steady_ticks` untimed.
std::int64_t FirstTimedTick(int n, int steady_ticks) { return n + 1 + steady_ticks; }

/// The block in a diagram, its window filled with MakeWindow() through its discrete state.
class BlockRig {
 public:
  BlockRig(int joints, int n, int hyperparameter_period_ticks, int worker_threads) {
    DiagramBuilder builder;
    auto& source = builder.Add<bench::SignalSource>("signals", Signals(joints));
    gp_ = &builder.Add<GaussianProcessErrorModel>(
        "gp", Model(joints), GpParams(n, hyperparameter_period_ticks, worker_threads), kSignalTickSec);
    for (const char* port : {"q", "qdot", "qdd_desired", "qdd_actual", "tau"}) {
      builder.Connect(source.output(port), gp_->input(port));
    }
    diagram_ = std::make_unique<Diagram>(builder.Build());
    context_ = diagram_->CreateContext();
    const Window window = MakeWindow(joints, n);
    Eigen::MatrixXd inputs(3 * joints, n), targets(n, joints);
    for (int k = 0; k < n; ++k) {
      inputs.col(k) = window.points[k];
      targets.row(k) = window.targets[k].transpose();
    }
    const JointSignals& x = Signals(joints);
    Set("window_inputs", Eigen::Map<const Eigen::VectorXd>(inputs.data(), inputs.size()));
    Set("window_targets", Eigen::Map<const Eigen::VectorXd>(targets.data(), targets.size()));
    Set("window_count", Eigen::VectorXd::Constant(1, n));
    Set("window_next_slot", Eigen::VectorXd::Zero(1));
    Set("has_previous_tick", Eigen::VectorXd::Ones(1));
    Set("previous_q", x.q.col(n));
    Set("previous_qdot", x.qdot.col(n));
    Set("previous_tau", x.tau.col(n));
    tick_ = n + 1;
    while (tick_ < FirstTimedTick(n, kBlockSteadyTicks)) Step();
  }
  void Step() {
    context_->SetTick(tick_, static_cast<double>(tick_) * kSignalTickSec);
    diagram_->EvaluateOutputs(*context_);
    diagram_->ApplyDiscreteUpdates(*context_);
    ++tick_;
  }
  const GaussianProcessErrorModel& gp() const { return *gp_; }
  const Context& context() const { return *context_; }

 private:
  void Set(const std::string& name, const Eigen::VectorXd& value) {
    for (int i = 0; i < gp_->num_discrete_states(); ++i) {
      if (gp_->discrete_state_name(i) == name) return context_->SetDiscreteState(*gp_, DiscreteStateIndex{i}, value);
    }
    throw std::logic_error("GaussianProcessErrorModel has no discrete state '" + name + "'");
  }
  GaussianProcessErrorModel* gp_ = nullptr;
  std::unique_ptr<Diagram> diagram_;
  std::unique_ptr<Context> context_;
  std::int64_t tick_ = 0;
};

/// The reference, its window filled with MakeWindow().
class ReferenceRig {
 public:
  ReferenceRig(int joints, int n) : signals_(Signals(joints)), reference_(Model(joints), GpParams(n)) {
    const Window window = MakeWindow(joints, n);
    reference_.FillWindow(window.points, window.targets, signals_.q.col(n), signals_.qdot.col(n), signals_.tau.col(n));
    tick_ = n + 1;
    while (tick_ < FirstTimedTick(n, kReferenceSteadyTicks)) Step();
  }
  void Step() {
    const int c = static_cast<int>(tick_ % signals_.samples());
    benchmark::DoNotOptimize(reference_.Tick(signals_.q.col(c), signals_.qdot.col(c), signals_.qdd_desired.col(c),
                                             signals_.qdd_actual.col(c), signals_.tau.col(c)));
    ++tick_;
  }
  const ReferenceGpErrorModel& reference() const { return reference_; }

 private:
  const JointSignals& signals_;
  ReferenceGpErrorModel reference_;
  std::int64_t tick_ = 0;
};

/// Timed ticks of the reference: few at large N (about 1.7 N^3 multiply-adds per joint and tick).
int ReferenceTicks(int joints, int n) {
  const double seconds_per_tick = 1.7 * joints * static_cast<double>(n) * n * n / 2e9;  // ~2 GFlop/s, one core
  const double ticks = 0.5 / seconds_per_tick;                                          // ~0.5 s per benchmark
  return static_cast<int>(std::min(300.0, std::max(2.0, ticks)));
}

using Key = std::pair<int, int>;  // joints, N
std::map<Key, SampleSummary>& ReferenceResults() {
  static std::map<Key, SampleSummary> results;
  return results;
}

/// Times `ticks` reference ticks (the reference row's work, and the block row's if it runs alone).
SampleSummary MeasureReference(int joints, int n, int ticks) {
  ReferenceRig rig(joints, n);
  std::vector<double> samples;
  for (int k = 0; k < ticks; ++k) {
    const auto start = std::chrono::steady_clock::now();
    rig.Step();
    samples.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count());
  }
  return SummarizeSamples(samples);
}

void BM_GpReferenceTick(benchmark::State& state) {
  const int joints = static_cast<int>(state.range(0)), n = static_cast<int>(state.range(1));
  ReferenceRig rig(joints, n);
  const std::int64_t accepted_before = rig.reference().accepted();
  const std::int64_t updates_before = accepted_before + rig.reference().rejected();
  {
    bench::TickTimer timer(state);
    for (auto _ : state) {
      timer.Start();
      rig.Step();
      timer.Stop();
    }
    ReferenceResults()[{joints, n}] = timer.Summary();
  }
  state.counters["accept_rate"] =
      static_cast<double>(rig.reference().accepted() - accepted_before) /
      static_cast<double>(rig.reference().accepted() + rig.reference().rejected() - updates_before);
}

void BM_GpBlockTick(benchmark::State& state) {
  const int joints = static_cast<int>(state.range(0)), n = static_cast<int>(state.range(1));
  const int period = static_cast<int>(state.range(2)), workers = static_cast<int>(state.range(3));
  if (ReferenceResults().count({joints, n}) == 0) {  // run alone (a filter): measure the reference here
    ReferenceResults()[{joints, n}] = MeasureReference(joints, n, ReferenceTicks(joints, n));
  }
  const SampleSummary reference = ReferenceResults()[{joints, n}];
  BlockRig rig(joints, n, period, workers);
  const GaussianProcessErrorModel& gp = rig.gp();
  const std::int64_t accepted_before = gp.AcceptedUpdates(rig.context());
  const std::int64_t updates_before = accepted_before + gp.RejectedUpdates(rig.context());
  SampleSummary block;
  {
    bench::TickTimer timer(state);
    for (auto _ : state) {
      timer.Start();
      rig.Step();
      timer.Stop();
    }
    block = timer.Summary();
  }
  const double updates =
      static_cast<double>(gp.AcceptedUpdates(rig.context()) + gp.RejectedUpdates(rig.context()) - updates_before);
  state.counters["accept_rate"] = static_cast<double>(gp.AcceptedUpdates(rig.context()) - accepted_before) / updates;
  state.counters["jitter"] = static_cast<double>(gp.JitterRecoveries(rig.context()));
  state.counters["reference_median_us"] = reference.median;
  state.counters["speedup_median"] = reference.median / block.median;
  state.counters["speedup_p99"] = reference.p99 / block.p99;
}

const bool registered = [] {
  for (const int joints : {1, 7}) {
    for (const int n : {25, 50, 100, 200, 500, 1000}) {
      benchmark::RegisterBenchmark("BM_GpReferenceTick", BM_GpReferenceTick)
          ->ArgNames({"joints", "N"})
          ->Args({joints, n})
          ->Iterations(ReferenceTicks(joints, n))
          ->Unit(benchmark::kMicrosecond);
      for (const int period : {1, 10, 20, 100}) {
        for (const int workers : {1, 2}) {
          if (joints == 1 && workers > 1) continue;
          benchmark::internal::Benchmark* block = benchmark::RegisterBenchmark("BM_GpBlockTick", BM_GpBlockTick)
                                                      ->ArgNames({"joints", "N", "period", "workers"})
                                                      ->Args({joints, n, period, workers})
                                                      ->UseRealTime()
                                                      ->Unit(benchmark::kMicrosecond);
          // An O(N^2) update costs more the earlier the slot that changes, and the slots go round in N ticks:
          // the amortised rows with large windows time one whole round (0.3 s would be a few early slots).
          if (period > 1 && n >= kWholeRoundWindow) {
            block->Iterations(n);
          } else {
            block->MinTime(0.3);
          }
        }
      }
    }
  }
  return true;
}();

}  // namespace
}  // namespace idlearn
