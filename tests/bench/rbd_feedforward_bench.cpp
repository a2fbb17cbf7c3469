// The rigid-body feedforward of the KUKA LWR 4+ (7 DoF): tau = M_hat(q) qdd_d + h_hat(q, qdot) of the fitted
// baseline model (plants/models/kuka_lwr4_fitted.urdf), along recorded sinusoidal joint signals, by each
// implementation side by side: newton_euler:0 through Simbody (ChainInverseDynamicsModel: one Stage::Dynamics
// realization and a sum over the links), newton_euler:1 by recursive Newton-Euler (RecursiveNewtonEulerModel,
// the KUKA study's default, `model.dynamics`).
// BM_RbdModelTorque: the model's CalcTorque alone. BM_RbdFeedforwardBlock: the RbdFeedforward block's output in
// a diagram (one EvaluateOutputs per tick: the model call plus the framework's port plumbing).
// Counters: per-tick median_us, p99_us, p999_us, max_us.

#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <cstdint>
#include <memory>

#include "blocks/framework/context.h"
#include "blocks/framework/diagram.h"
#include "blocks/framework/diagram_builder.h"
#include "blocks/models/recursive_newton_euler_model.h"
#include "blocks/rbd_feedforward.h"
#include "plants/chain_inverse_dynamics_model.h"
#include "plants/kuka_lwr4_model.h"
#include "tests/bench/joint_signals.h"
#include "tests/bench/tick_timer.h"

namespace idlearn {
namespace {

std::shared_ptr<const InverseDynamicsModel> FittedKukaModel(bool newton_euler) {
  static const auto simbody = std::make_shared<const ChainInverseDynamicsModel>(KukaLwr4FittedChain());
  static const auto recursive = std::make_shared<const RecursiveNewtonEulerModel>(KukaLwr4FittedChain());
  if (newton_euler) return recursive;
  return simbody;
}

const bench::JointSignals& Signals() {
  static const bench::JointSignals signals(*FittedKukaModel(false));
  return signals;
}

void BM_RbdModelTorque(benchmark::State& state) {
  const InverseDynamicsModel& model = *FittedKukaModel(state.range(0) != 0);
  const bench::JointSignals& x = Signals();
  std::unique_ptr<BlockWorkspace> workspace = model.MakeWorkspace();
  Eigen::VectorXd tau(model.num_joints());
  int k = 0;
  bench::TickTimer timer(state);
  for (auto _ : state) {
    timer.Start();
    model.CalcTorque(x.q.col(k), x.qdot.col(k), x.qdd_desired.col(k), tau, workspace.get());
    benchmark::DoNotOptimize(tau.data());
    timer.Stop();
    k = (k + 1) % x.samples();
  }
}

void BM_RbdFeedforwardBlock(benchmark::State& state) {
  DiagramBuilder builder;
  auto& source = builder.Add<bench::SignalSource>("signals", Signals());
  auto& feedforward = builder.Add<RbdFeedforward>("rbd_feedforward", FittedKukaModel(state.range(0) != 0));
  for (const char* port : {"q", "qdot", "qdd_desired"}) builder.Connect(source.output(port), feedforward.input(port));
  const Diagram diagram = builder.Build();
  std::unique_ptr<Context> context = diagram.CreateContext();
  const OutputPort tau = feedforward.output("tau_rbd");
  std::int64_t tick = 0;
  bench::TickTimer timer(state);
  for (auto _ : state) {
    timer.Start();
    context->SetTick(tick, static_cast<double>(tick) * bench::kSignalTickSec);
    diagram.EvaluateOutputs(*context);
    benchmark::DoNotOptimize(context->output(tau).data());
    timer.Stop();
    ++tick;
  }
}

BENCHMARK(BM_RbdModelTorque)->ArgName("newton_euler")->Arg(0)->Arg(1)->MinTime(0.3)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RbdFeedforwardBlock)->ArgName("newton_euler")->Arg(0)->Arg(1)->MinTime(0.3)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace idlearn
